-- expect: scenario.vehicle.wheel_radius = -0.2: expected a number
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  vehicle = { wheel_radius = -0.2 },
}
