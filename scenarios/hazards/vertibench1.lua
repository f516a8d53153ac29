-- Hazard suite world (scenarios/hazards.lua): Verti-Bench world 1 (64.5 m, 0-16.0 m)
return require("hazard_world")("vertibench1", { file = "../../assets/terrain/vertibench_1.bmp", size = { x = 64.5, y = 64.5 }, height_range = { min = 0, max = 16.0 } })
