-- expect: scenario.planner.name = 3: expected a string
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  planner = { name = 3 },
}
