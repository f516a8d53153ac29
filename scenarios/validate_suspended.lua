-- α/β validation of the scout2 with its suspension (axle = "suspended"), the vehicle the shipped
-- hills, forest and demo scripts drive: the same edges, terrains, speeds and grid as
-- validate_default.lua (rigid axles), so the two results compare cell by cell. docs/validate.md
-- reports both.
return {
  name = "validate_suspended",
  seed = 1,
  vehicle = { preset = "scout2", name = "scout2_suspended", axle = "suspended" },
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
