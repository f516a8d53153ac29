-- Hazard suite world (scenarios/hazards.lua): a real lunar DEM patch, about 78 x 78 m, 6.9 m relief
return require("hazard_world")("moon", { file = "../../assets/terrain/moon_dem.tif", resample = 0.25 })
