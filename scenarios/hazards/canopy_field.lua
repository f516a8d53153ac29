-- Hazard suite world (scenarios/hazards.lua): five canopies from 1.2 m up (8 m wide at (+-6, +-6), 6 m at the centre)
return {
  name = "canopy_field",
  terrain = { generate = { kind = "flat", size = 30 }, obstacles = { { kind = "canopy", x = -6, y = -6, canopy_radius = 4 }, { kind = "canopy", x = 6, y = 6, canopy_radius = 4 }, { kind = "canopy", x = -6, y = 6, canopy_radius = 4 }, { kind = "canopy", x = 6, y = -6, canopy_radius = 4 }, { kind = "canopy", x = 0, y = 0, canopy_radius = 3 } } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
