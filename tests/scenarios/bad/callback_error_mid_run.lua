-- expect: callback_error_mid_run.lua:6: boom at
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  -- raised while the tick's sensing and planning run beside physics: the run must still end cleanly
  on_tick = function(sim, t) if t > 1 then error(string.format("boom at %.1f s", t)) end end,
}
