-- Hazard suite world (scenarios/hazards.lua): vertical 0.5 m steps up to a plateau at x in [-3, 3] (z 1 m) and down again; no ramp
return require("hazard_world")("terrace", { generate = { kind = "terrace", size = 30, steps = 2, step_height = 0.5 } })
