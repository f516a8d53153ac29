-- Hazard suite world (scenarios/hazards.lua): the whole ERC 2022 Mars Yard DEM, 50 x 50 m
return require("hazard_world")("marsyard2022", { file = "../../assets/terrain/marsyard2022.tif" })
