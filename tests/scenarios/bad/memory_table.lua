-- expect: memory limit of 32 MB exceeded
-- env: HAPSIM_LUA_MEMORY_MB=32
-- A table that grows in a callback.
local t = {}
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 },
  on_tick = function(sim) for i = 1, 1e7 do t[#t + 1] = {i} end end,
}
