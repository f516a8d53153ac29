-- expect: set_newindex_error.lua:7: read-only
-- args: --set planner.slope_max_deg=18
-- --set writes through the script's __newindex, protected.
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 },
  planner = setmetatable({}, { __newindex = function() error("read-only") end }),
}
