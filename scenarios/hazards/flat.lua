-- Hazard suite world (scenarios/hazards.lua): flat 30 m square, for starts near its edge
return require("hazard_world")("flat", { generate = { kind = "flat", size = 30 } })
