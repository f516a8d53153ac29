-- expect: expected one of reached, tipped
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  on_start = function(sim) sim.stop("exploded") end,
}
