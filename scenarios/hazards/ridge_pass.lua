-- Hazard suite world (scenarios/hazards.lua): the same ridge cut to the ground for |y| <= 2
return require("hazard_world")("ridge_pass", { generate = { kind = "knife_ridge", size = 30, height = 3, angle_deg = 50, pass_width = 4 } })
