-- expect: bad_placement.lua:5: scenario.terrain.obstacles[1].placement = "floating": expected one of ground, world
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "mesh", file = "../../../assets/terrain/hills.ply",
                              placement = "floating" } } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
