-- Hazard suite world (scenarios/hazards.lua): four 5 m pits, 1.5 m deep, centred at (+-7.5, +-7.5)
return {
  name = "pits_grid",
  terrain = { generate = { kind = "pits", size = 30, count = 2, depth = 1.5, pit_size = 5 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
