-- Hazard suite world (scenarios/hazards.lua): a 2 m knife ridge with 60 deg flanks, no pass
return require("hazard_world")("ridge60", { generate = { kind = "knife_ridge", size = 30, height = 2, angle_deg = 60 } })
