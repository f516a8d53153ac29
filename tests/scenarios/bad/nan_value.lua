-- expect: scenario.start.x = nan
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0/0, y = 0 }, goal = { x = 5, y = 5 },
}
