-- expect: expected either goal or goals, not both
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, goals = { { x = 1, y = 0 } } }
