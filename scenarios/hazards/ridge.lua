-- Hazard suite world (scenarios/hazards.lua): a knife ridge along y at x = 0, 3 m high, 50 deg flanks, no pass
return require("hazard_world")("ridge", { generate = { kind = "knife_ridge", size = 30, height = 3, angle_deg = 50 } })
