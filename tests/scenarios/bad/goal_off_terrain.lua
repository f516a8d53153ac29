-- expect: goal (50, 5) is off the terrain
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 50, y = 5 },
}
