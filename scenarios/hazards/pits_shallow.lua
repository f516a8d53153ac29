-- Hazard suite world (scenarios/hazards.lua): nine 3 m pits only 0.3 m deep (above the 0.135 m clearance), centred at -10, 0, 10 in x and y
return {
  name = "pits_shallow",
  terrain = { generate = { kind = "pits", size = 30, count = 3, depth = 0.3, pit_size = 3 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
