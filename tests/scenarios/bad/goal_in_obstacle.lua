-- expect: goal (5, 5) is inside obstacle
return {
  terrain = { file = "../../../assets/terrain/hills.ply",
              obstacles = { { kind = "box", x = 5, y = 5, size_x = 2, size_y = 2, height = 1 } } },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
