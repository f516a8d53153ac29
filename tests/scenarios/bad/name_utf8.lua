-- expect: scenario.name = "caf\xe9": expected a name in valid UTF-8
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, name = "caf\xe9" }
