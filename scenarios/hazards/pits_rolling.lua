-- Hazard suite world (scenarios/hazards.lua): one 6 m pit, 3 m deep, in rolling ground (1 m amplitude)
return require("hazard_world")("pits_rolling", { generate = { kind = "pits", size = 30, depth = 3, pit_size = 6, amplitude = 1.0, seed = 2 } })
