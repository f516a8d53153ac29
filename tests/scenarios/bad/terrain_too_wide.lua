-- expect: terrain_too_wide.lua: scenario.map.resolution = 0.1: the explored mask over the terrain's 100000 x 100000 m would have 1e+12 cells; expected at most 100000000 (a coarser map.resolution or a smaller terrain)
-- A 100 km DEM (11 x 11 samples 10 km apart) at the default 0.1 m map: the explored mask, one
-- byte per map cell over the whole terrain, would be a terabyte.
return {
  terrain = { file = "wide_100km.asc" },
  start = { x = 0, y = 0 }, goal = { x = 8, y = 0 },
}
