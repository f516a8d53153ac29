-- expect: scenario.name = "a\x00b": expected a string without NUL bytes
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, name = "a\0b" }
