-- expect: corrupt.ply
return {
  terrain = { file = "corrupt.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
