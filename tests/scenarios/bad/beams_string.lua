-- expect: scenario.lidar.beams = "16": expected an integer
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, lidar = { beams = "16" } }
