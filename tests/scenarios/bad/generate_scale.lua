-- expect: scenario.terrain.scale = 2: expected no scale with terrain.generate
return { terrain = { generate = { kind = "flat", size = 20 }, scale = 2 },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 } }
