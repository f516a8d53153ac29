-- Hazard suite world (scenarios/hazards.lua): one 6 m pit, 1 m deep, with a 15 deg ramp along its west wall from the south rim (x -3..-1, y -3..0.73)
return require("hazard_world")("pits_ramp", { generate = { kind = "pits", size = 30, depth = 1, pit_size = 6, ramp_deg = 15 } })
