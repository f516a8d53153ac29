-- Hazard suite world (scenarios/hazards.lua): one 5 m pit, 2 m deep with vertical walls, at the centre of a flat 30 m square
return require("hazard_world")("pits", { generate = { kind = "pits", size = 30, depth = 2, pit_size = 5 } })
