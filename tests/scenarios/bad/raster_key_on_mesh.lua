-- expect: raster_key_on_mesh.lua:3: scenario.terrain.region = <table>: expected no region: it applies to raster terrain files only
return {
  terrain = { file = "../../../assets/terrain/hills.ply", region = { x_min = 0, y_min = 0, x_max = 5, y_max = 5 } },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
