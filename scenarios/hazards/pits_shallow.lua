-- Hazard suite world (scenarios/hazards.lua): nine 3 m pits only 0.3 m deep (above the 0.135 m clearance), centred at -10, 0, 10 in x and y
return require("hazard_world")("pits_shallow", { generate = { kind = "pits", size = 30, count = 3, depth = 0.3, pit_size = 3 } })
