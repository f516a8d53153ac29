-- expect: scenario.name = "../x": expected a plain file name
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, name = "../x" }
