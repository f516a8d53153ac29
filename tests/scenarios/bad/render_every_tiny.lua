-- expect: scenario.render.every_s = 1e-09: expected 0 (no frames) or a period of at least 0.05 s
-- A frame every nanosecond of sim time would be 2e10 frames: refused before the run.
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  render = { every_s = 1e-9 },
}
