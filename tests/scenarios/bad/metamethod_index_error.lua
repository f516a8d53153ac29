-- expect: metamethod_index_error.lua:6: no such key
-- A scenario table whose __index errors: read under a protected call, so the user's error and
-- line come back (an unprotected read aborted the process).
return setmetatable({ terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, }, { __index = function(t, k) error("no such key") end })
