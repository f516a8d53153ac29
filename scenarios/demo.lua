-- The README's main job: HAP drives the Scout across the hills (the paper's scenario 1), short.
return {
  name = "demo",
  seed = 1,
  terrain = { file = "../assets/terrain/hills.ply" },
  start = { x = -13.0, y = 13.0, yaw = 0.0 },
  goal = { x = 6.0, y = 13.0 },
  goal_tolerance = 0.5,
  vehicle = "scout2",
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 20 },
  limits = { sim_time_s = 90 },
}
