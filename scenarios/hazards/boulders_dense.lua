-- Hazard suite world (scenarios/hazards.lua): 150 boulders on rolling ground; clear discs as boulders.lua
return require("hazard_world")("boulders_dense", { generate = { kind = "boulders", size = 30, count = 150, amplitude = 0.5, seed = 3 } })
