-- expect: map_too_fine.lua:5: scenario.map.resolution = 0.01: expected a resolution that keeps the 1000 x 1000 m window within 4000000 cells (it has 10000000000)
-- A 1000 m map at 1 cm would need ~200 GB: refused at load, before anything is allocated.
return {
  terrain = { generate = { kind = "flat", size = 30 } },
  map = { width = 1000, height = 1000, resolution = 0.01 },
  start = { x = 0, y = 0 }, goal = { x = 8, y = 0 },
}
