-- Hazard suite world (scenarios/hazards.lua): the whole ERC 2022 Mars Yard DEM, 50 x 50 m
return {
  name = "marsyard2022",
  terrain = { file = "../../assets/terrain/marsyard2022.tif" },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
