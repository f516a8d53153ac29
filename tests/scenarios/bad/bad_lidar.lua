-- expect: scenario.lidar.beams = 0: expected an integer in [1, 256]
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  lidar = { beams = 0 },
}
