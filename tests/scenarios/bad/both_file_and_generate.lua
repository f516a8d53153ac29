-- expect: exactly one of terrain.file and terrain.generate
return {
  terrain = { file = "../../../assets/terrain/hills.ply", generate = { kind = "flat" } },
  start = { x = 0, y = 0 }, goal = { x = 2, y = 2 },
}
