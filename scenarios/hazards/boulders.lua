-- Hazard suite world (scenarios/hazards.lua): 60 boulders 0.2-0.6 m high; clear 3 m discs at the centre and at (+-12, +-12)
return require("hazard_world")("boulders", { generate = { kind = "boulders", size = 30, count = 60, seed = 1 } })
