-- Hazard suite world (scenarios/hazards.lua): four 5 m pits, 1.5 m deep, centred at (+-7.5, +-7.5)
return require("hazard_world")("pits_grid", { generate = { kind = "pits", size = 30, count = 2, depth = 1.5, pit_size = 5 } })
