-- expect: corrupt.tif: cannot read (
return {
  terrain = { file = "corrupt.tif" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
