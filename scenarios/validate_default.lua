-- α/β validation of the default vehicle (the Scout 2.0-like scout2) for the planner's default
-- feasibility settings: edges of one planner step (0.5 m) on the paper's hills and forest and on
-- a steep generated terrain (hills with twice the relief, slopes to ~55°), each judged by the
-- planner's check on the map the LiDAR builds on the way there and driven from rest at two
-- speeds. docs/validate.md explains the method and reports the result.
return {
  name = "validate_default",
  seed = 1,
  vehicle = "scout2",
  lidar = "vlp16",
  terrains = {
    { name = "hills", file = "../assets/terrain/hills.ply" },
    { name = "forest", file = "../assets/terrain/forest.glb" },
    { name = "steep", generate = { kind = "hills", seed = 2 }, z_scale = 2.0 },
  },
  edges = {
    count = 1200,
    headings = 4,
    speeds = { 0.5, 1.0 },
    slope_bins_deg = { 0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 60 },
    roughness_bins = { 0, 0.006, 0.012, 0.05 },
  },
  sense = { from = 4.0, to = 1.0, step = 0.25 },
  grid = {
    slope_max_deg = { 10, 15, 20, 22.5, 25, 27.5, 30, 32.5, 35, 37.5, 40, 45 },
    slope_sum_max = { 1.6, 2.4, 3.2, 4.0, 4.8, 6.4 },
  },
  confidence = 0.95,
  max_false_accept = 0.01,
  closed_loop = { "demo.lua", "hills.lua", "forest.lua" },
}
