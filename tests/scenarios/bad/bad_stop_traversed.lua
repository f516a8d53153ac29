-- expect: expected one of reached, tipped, stuck, fell_off, timeout, unreachable, physics_error
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  on_start = function(sim) sim.stop("traversed") end,
}
