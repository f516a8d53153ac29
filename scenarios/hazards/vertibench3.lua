-- Hazard suite world (scenarios/hazards.lua): Verti-Bench world 3 (64.5 m, 0-9.6 m)
return {
  name = "vertibench3",
  terrain = { file = "../../assets/terrain/vertibench_3.bmp", size = { x = 64.5, y = 64.5 }, height_range = { min = 0, max = 9.6 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
