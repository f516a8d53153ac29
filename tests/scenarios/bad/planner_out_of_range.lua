-- expect: scenario.planner.saturation_sectors = 9: expected an integer in [1, 8]
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  planner = { saturation_sectors = 9 },
}
