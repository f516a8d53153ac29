-- expect: no_such_terrain.ply
return {
  terrain = { file = "no_such_terrain.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
