-- Hazard suite world (scenarios/hazards.lua): one 6 m pit, 1 m deep, with a 15 deg ramp along its west wall from the south rim (x -3..-1, y -3..0.73)
return {
  name = "pits_ramp",
  terrain = { generate = { kind = "pits", size = 30, depth = 1, pit_size = 6, ramp_deg = 15 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
