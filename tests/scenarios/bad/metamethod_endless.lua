-- expect: instruction budget exhausted
-- An __index that never returns: the instruction budget holds inside metamethods too.
return setmetatable({ terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, }, { __index = function() while true do end end })
