-- Hazard suite world (scenarios/hazards.lua): a 1.5 m ridge with 45 deg flanks and a 3 m pass at y = 0
return {
  name = "ridge45_pass",
  terrain = { generate = { kind = "knife_ridge", size = 30, height = 1.5, angle_deg = 45, pass_width = 3 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
