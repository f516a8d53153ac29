-- The README's main job: HAP drives the Scout across the hills (the paper's scenario 1), short.
return {
  name = "demo",
  -- The closed loop is seed-sensitive here (docs/planner.md): with this code, seeds 1-5 end
  -- stuck, reached, timeout, reached, reached. Seed 4 is shipped so the main job shows a whole
  -- run; `hapsim run scenarios/demo.lua --seed N` tries others.
  seed = 4,
  terrain = { file = "../assets/terrain/hills.ply" },
  start = { x = -13.0, y = 13.0, yaw = 0.0 },
  goal = { x = 6.0, y = 13.0 },
  goal_tolerance = 0.5,
  vehicle = "scout2",
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 20 },
  limits = { sim_time_s = 90 },
}
