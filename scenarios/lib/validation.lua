-- The α/β validation shared by validate_default.lua and validate_suspended.lua: the terrains,
-- edges, speeds, sensing distances and α/β grid, so the two vehicles' results compare cell by
-- cell. `validation { name = ..., vehicle = ... }` returns the whole validation table with the
-- given fields added (or replacing the shared ones). Paths are relative to the script that
-- requires this module (scenarios/).
return function(fields)
  local spec = {
    seed = 1,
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
  for key, value in pairs(fields) do
    spec[key] = value
  end
  return spec
end
