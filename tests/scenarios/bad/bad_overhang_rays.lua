-- expect: bad_overhang_rays.lua:4: scenario.map.overhang_rays = "yes": expected true or false
return {
  terrain = { generate = { kind = "flat", size = 20 } },
  map = { overhang_rays = "yes" },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
