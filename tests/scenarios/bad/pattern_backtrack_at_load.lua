-- expect: ran past its CPU-time limit of 1 s
-- env: HAPSIM_LUA_CPU_S=1
-- The same while the script loads.
string.match(string.rep("a", 40) .. "b", string.rep("a?", 40) .. string.rep("a", 40) .. "c")
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, }
