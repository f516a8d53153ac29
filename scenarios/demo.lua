-- The README's main job: HAP drives the Scout across the hills (the paper's scenario 1), short.
return {
  name = "demo",
  -- The closed loop is seed-sensitive (docs/planner.md); here seeds 1-6 all reach the goal (at
  -- 83.6, 42.4, 42.5, 44.2, 41.8 and 66.5 s). `hapsim run scenarios/demo.lua --seed N` tries others.
  seed = 1,
  terrain = { file = "../assets/terrain/hills.ply" },
  start = { x = -13.0, y = 13.0, yaw = 0.0 },
  goal = { x = 6.0, y = 13.0 },
  goal_tolerance = 0.5,
  vehicle = { preset = "scout2", axle = "suspended" },  -- as hills.lua, which says why
  lidar = "vlp16",
  -- alpha and beta as validated for this vehicle (scenarios/validate_suspended.lua)
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 90 },
}
