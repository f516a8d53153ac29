-- Hazard suite world (scenarios/hazards.lua): the same steps, with a 4.8 deg ramp strip along y > 10
return require("hazard_world")("terrace_ramp", { generate = { kind = "terrace", size = 30, steps = 2, step_height = 0.5, ramp_width = 5 } })
