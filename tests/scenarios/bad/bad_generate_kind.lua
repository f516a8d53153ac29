-- expect: scenario.terrain.generate.kind = "mountains": expected one of
return {
  terrain = { generate = { kind = "mountains" } },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
