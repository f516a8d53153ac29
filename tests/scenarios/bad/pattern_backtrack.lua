-- expect: ran past its CPU-time limit of 1 s
-- env: HAPSIM_LUA_CPU_S=1
-- A backtracking pattern runs in C, where the instruction budget cannot see: the CPU-time
-- watchdog ends it (and removes the run folder the run had begun).
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 },
  on_tick = function(sim)
    string.find(string.rep("a", 40), string.rep("a?", 40) .. string.rep("a", 40))
  end,
}
