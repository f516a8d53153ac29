-- expect: __gc finalizers are not allowed
-- An endless finalizer: hooks are off inside finalizers, so nothing could stop it.
return setmetatable({ terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, }, { __gc = function() while true do end end })
