-- expect: scenario.render.layers = <table>: expected a list of layer names
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  render = { layers = { 1, 2 } },
}
