-- expect: bad_canopy.lua:5: scenario.terrain.obstacles[1].canopy_top = 1: expected a height above canopy_base = 1.2 m
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "canopy", x = 0, y = 0,
                              canopy_top = 1 } } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
