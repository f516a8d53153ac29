-- Hazard suite world (scenarios/hazards.lua): a 10 m wide tree canopy from 1.2 m up over flat ground; its trunk at the centre
return require("hazard_world")("canopy", { generate = { kind = "flat", size = 30 }, obstacles = { { kind = "canopy", x = 0, y = 0, canopy_base = 1.2, canopy_top = 3.0, canopy_radius = 5 } } })
