-- expect: start is required
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  goal = { x = 5, y = 5 },
}
