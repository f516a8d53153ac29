-- Hazard suite world (scenarios/hazards.lua): 150 boulders on rolling ground; clear discs as boulders.lua
return {
  name = "boulders_dense",
  terrain = { generate = { kind = "boulders", size = 30, count = 150, amplitude = 0.5, seed = 3 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
