-- Hazard suite world (scenarios/hazards.lua): a 2 m knife ridge with 60 deg flanks, no pass
return {
  name = "ridge60",
  terrain = { generate = { kind = "knife_ridge", size = 30, height = 2, angle_deg = 60 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
