-- The paper's scenario 1 (Fig. 5): HAP crosses the hills (32 x 32 m, 0.55-2.97 m) from the west
-- edge to the east side beyond the long north-south ridge, with no prior map.
return {
  name = "hills",
  seed = 1,
  terrain = { file = "../assets/terrain/hills.ply" },
  start = { x = -14.5, y = -0.5, yaw = 0.0 },
  goal = { x = 13.5, y = 6.5 },
  goal_tolerance = 0.5,
  vehicle = "scout2",
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 20 },
  limits = { sim_time_s = 300 },
}
