-- Hazard suite world (scenarios/hazards.lua): a real lunar DEM patch, about 78 x 78 m, 6.9 m relief
return {
  name = "moon",
  terrain = { file = "../../assets/terrain/moon_dem.tif", resample = 0.25 },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
