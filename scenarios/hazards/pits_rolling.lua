-- Hazard suite world (scenarios/hazards.lua): one 6 m pit, 3 m deep, in rolling ground (1 m amplitude)
return {
  name = "pits_rolling",
  terrain = { generate = { kind = "pits", size = 30, depth = 3, pit_size = 6, amplitude = 1.0, seed = 2 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
