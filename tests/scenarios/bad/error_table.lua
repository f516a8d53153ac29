-- expect: error_table.lua:6: error object is a table value
-- error({}) carries no message: the line that raised it is named.
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 },
  on_start = function(sim) error({}) end,
}
