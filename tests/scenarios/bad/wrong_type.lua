-- expect: scenario.goal_tolerance = "half": expected a number
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  goal_tolerance = "half",
}
