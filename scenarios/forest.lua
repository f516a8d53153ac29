-- The paper's scenario 2: a 43.76 x 43.79 m forest floor (0.582-1.426 m) with trees and rocks.
-- HAP crosses it corner to corner with no prior map.
return {
  name = "forest",
  -- Corner to corner (53 m) is the longest forest crossing and seed-sensitive: some seeds end
  -- `stuck` against a rock's flank or a trunk, and seed 3 climbs a rock's flank at (6.6, 12.0),
  -- stalls on it, turns there and tips over at 88.1 s (tests/golden/runs.tsv; docs/planner.md,
  -- known limits). Seeds 1-12: 11 reach the goal.
  seed = 3,
  terrain = { file = "../assets/terrain/forest.glb" },
  start = { x = -18.8, y = -18.8, yaw = 0.785 },
  goal = { x = 18.8, y = 18.8 },
  goal_tolerance = 0.5,
  -- the Scout 2.0's suspension: with rigid axles the chassis stands on three wheels on twisted
  -- ground and cannot turn on the spot on the hill slopes (docs/planner.md, closed loop)
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  -- alpha and beta as validated for this vehicle (scenarios/validate_suspended.lua)
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
