-- expect: scenario.terrain.offset = <table>: expected no offset with terrain.generate
return { terrain = { generate = { kind = "flat", size = 20 }, offset = { z = 1 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 } }
