-- expect: __gc finalizers are not allowed
-- A finalizer would run at lua_close, after the run (and its sim) are gone.
local keep = setmetatable({}, { __gc = function() print("late") end })
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, }
