-- expect: start (-40, 0) is off the terrain
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = -40, y = 0 }, goal = { x = 5, y = 5 },
}
