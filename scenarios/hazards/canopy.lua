-- Hazard suite world (scenarios/hazards.lua): a 10 m wide tree canopy from 1.2 m up over flat ground; its trunk at the centre
return {
  name = "canopy",
  terrain = { generate = { kind = "flat", size = 30 }, obstacles = { { kind = "canopy", x = 0, y = 0, canopy_base = 1.2, canopy_top = 3.0, canopy_radius = 5 } } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
