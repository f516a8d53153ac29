-- expect: start_does_not_fit.lua: start (9.900000, 0.000000): the vehicle does not fit on the terrain there
-- The centre is on the 20 m terrain, the wheels are not.
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 9.9, y = 0 }, goal = { x = 3, y = 0 } }
