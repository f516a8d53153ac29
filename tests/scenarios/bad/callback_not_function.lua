-- expect: scenario.on_tick = 5: expected a function
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  on_tick = 5,
}
