-- expect: bad_blind_fill_start_only.lua:4: scenario.map.blind_fill_start_only = 1: expected true or false
return {
  terrain = { generate = { kind = "flat", size = 20 } },
  map = { blind_fill_start_only = 1 },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
