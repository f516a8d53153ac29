-- Hazard suite world (scenarios/hazards.lua): 60 boulders 0.2-0.6 m high; clear 3 m discs at the centre and at (+-12, +-12)
return {
  name = "boulders",
  terrain = { generate = { kind = "boulders", size = 30, count = 60, seed = 1 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
