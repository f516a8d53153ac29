-- Hazard suite world (scenarios/hazards.lua): a 1.5 m ridge with 45 deg flanks and a 3 m pass at y = 0
return require("hazard_world")("ridge45_pass", { generate = { kind = "knife_ridge", size = 30, height = 1.5, angle_deg = 45, pass_width = 3 } })
