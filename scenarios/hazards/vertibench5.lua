-- Hazard suite world (scenarios/hazards.lua): Verti-Bench world 5 (64.5 m, 0-4.8 m)
return require("hazard_world")("vertibench5", { file = "../../assets/terrain/vertibench_5.bmp", size = { x = 64.5, y = 64.5 }, height_range = { min = 0, max = 4.8 } })
