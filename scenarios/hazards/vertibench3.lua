-- Hazard suite world (scenarios/hazards.lua): Verti-Bench world 3 (64.5 m, 0-9.6 m)
return require("hazard_world")("vertibench3", { file = "../../assets/terrain/vertibench_3.bmp", size = { x = 64.5, y = 64.5 }, height_range = { min = 0, max = 9.6 } })
