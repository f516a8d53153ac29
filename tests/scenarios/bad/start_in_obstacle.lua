-- expect: start (2, 2) is inside obstacle
return {
  terrain = { file = "../../../assets/terrain/hills.ply",
              obstacles = { { kind = "cylinder", x = 2, y = 2, radius = 0.5, height = 2 } } },
  start = { x = 2, y = 2 }, goal = { x = 5, y = 5 },
}
