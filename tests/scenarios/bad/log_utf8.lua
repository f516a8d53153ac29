-- expect: log_utf8.lua:6: bad argument #2 to 'log' (expected text in valid UTF-8)
-- sim.log text goes into result.json, which is UTF-8: refused where it is logged.
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 },
  on_start = function(sim) sim.log("note", "caf\xe9") end,
}
