-- The README's main job: HAP drives the Scout across the hills (the paper's scenario 1), short.
return {
  name = "demo",
  -- The closed loop is seed-sensitive (docs/planner.md). Seed 2 reaches the goal at 67.5 s
  -- (tests/golden/runs.tsv holds the exact run); of seeds 1-10, eight reach (49.4-67.5 s) and
  -- seeds 3 and 10 stop 0.6-0.8 m short of the goal until the time limit: the goal sits on a
  -- crest, no path to it passes the edge check within half its tolerance (docs/planner.md
  -- `goal_end_untrimmed`), and the path's end is cut back to keep the body on known ground.
  -- `hapsim run scenarios/demo.lua --seed N` tries others.
  seed = 2,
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
