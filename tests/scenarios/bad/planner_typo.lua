-- expect: unknown key 'scenario.planner.slope_maxx'
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  planner = { slope_maxx = 0.3 },
}
