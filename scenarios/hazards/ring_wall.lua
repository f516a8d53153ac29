-- Hazard suite world (scenarios/hazards.lua): flat, with a closed ring of 1 m walls around (8, 0)
return {
  name = "ring_wall",
  terrain = { generate = { kind = "flat", size = 30 }, obstacles = { { kind = "box", x = 8, y = 2.5, size_x = 5.4, size_y = 0.4, height = 1.0 }, { kind = "box", x = 8, y = -2.5, size_x = 5.4, size_y = 0.4, height = 1.0 }, { kind = "box", x = 5.5, y = 0, size_x = 0.4, size_y = 5.4, height = 1.0 }, { kind = "box", x = 10.5, y = 0, size_x = 0.4, size_y = 5.4, height = 1.0 } } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
