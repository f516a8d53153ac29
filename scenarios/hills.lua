-- The paper's scenario 1 (Fig. 5): HAP crosses the hills (32 x 32 m, 0.55-2.97 m) from the west
-- edge to the east side beyond the long north-south ridge, with no prior map.
return {
  name = "hills",
  seed = 1,
  terrain = { file = "../assets/terrain/hills.ply" },
  start = { x = -14.5, y = -0.5, yaw = 0.0 },
  goal = { x = 13.5, y = 6.5 },
  goal_tolerance = 0.5,
  -- the Scout 2.0's suspension: with rigid axles the chassis stands on three wheels on twisted
  -- ground and cannot turn on the spot on the hill slopes (docs/planner.md, closed loop)
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  -- alpha and beta as validated for this vehicle (scenarios/validate_suspended.lua)
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
