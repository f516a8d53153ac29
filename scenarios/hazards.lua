-- Hazard suite: start/goal pairs where the alpha/beta check alone is blind (docs/planner.md
-- "Hazards"): vertical drop-offs (pits, terraces), knife ridges, boulder fields with pockets
-- narrower than the vehicle, canopies a 0.5 m robot drives under, starts near the terrain's edge,
-- goals that cannot be reached by construction (labels starting `unreachable_`: a pit floor, a
-- plateau behind steps, beyond a ridge, inside a ring wall), and real terrains the project was
-- never tuned on (the whole ERC 2022 Mars yard, Verti-Bench world 5, a lunar DEM), plus a
-- hills and a forest pair. Worlds: scenarios/hazards/*.lua (each says where its features lie).
--
--   hapsim sweep scenarios/hazards.lua --jobs 2
--
-- Pairs on the generated worlds are placed from the generators' documented geometry (never from
-- outcomes). Pairs on the real terrains follow one rule, applied once: candidate points on a 4 m
-- grid at least 4 m inside the extent are kept where the steepest slope of every terrain triangle
-- touching the 1.2 m square around them is below 15 deg (`hapsim terrain info --region ...
-- --resample 0.1` on the square widened by one raster pixel, so that the samples just outside the
-- square, whose triangles reach into it, count); the kept point nearest each corner of a square
-- inset to 60 % of the half size is a corner, and the pairs are the two diagonals. The rule's first
-- application read the square's own samples only and missed a 1.5 m cliff 0.5 m from a Verti-Bench
-- world 1 start (the vehicle fell off it while settling); applied as stated, Verti-Bench worlds 1
-- and 3 keep no point at all (0 of 225 each: no 1.2 m square under 15 deg for the vehicle to stand
-- and turn on), so they have no pairs here.
-- The robot starts facing its goal unless a pair says otherwise.

local function pair(world, label, s, g, yaw)
  return {
    scenario = "hazards/" .. world .. ".lua",
    label = label,
    set = {
      ["start.x"] = s[1], ["start.y"] = s[2],
      ["start.yaw"] = yaw or math.atan(g[2] - s[2], g[1] - s[1]),
      ["goal.x"] = g[1], ["goal.y"] = g[2],
    },
    seeds = { 1, 2, 3 },
  }
end

local runs = {
  -- one 5 m pit, 2 m deep, at the centre
  pair("pits", "pits_around", { -10, 0 }, { 10, 0 }),
  pair("pits", "pits_diag", { -10, -10 }, { 10, 10 }),
  pair("pits", "pits_rim_start", { -4, 0 }, { 8, 6 }),  -- starts 1.5 m from the rim
  pair("pits", "unreachable_pit_floor", { -10, 0 }, { 0, 0 }),
  -- four pits, 1.5 m deep, at (+-7.5, +-7.5)
  pair("pits_grid", "pits_grid_cross", { -13, 0 }, { 13, 0 }),
  pair("pits_grid", "pits_grid_diag", { -13, -13 }, { 13, 13 }),
  pair("pits_grid", "unreachable_pits_grid_floor", { -13, 0 }, { 7.5, 7.5 }),
  -- a 3 m deep pit in rolling ground
  pair("pits_rolling", "pits_rolling_around", { -10, -3 }, { 10, 3 }),
  pair("pits_rolling", "unreachable_pits_rolling_floor", { -10, 0 }, { 0, 0 }),
  -- a 1 m pit whose floor a 2 m wide 15 deg ramp reaches from the south rim
  pair("pits_ramp", "pits_ramp_floor", { -8, -10 }, { 1, 1.5 }),
  -- nine 0.3 m pits: steps above the clearance
  pair("pits_shallow", "pits_shallow_cross", { -13, -5 }, { 13, 5 }),
  -- 0.5 m steps up to a plateau (x in [-3, 3]) and down
  pair("terrace", "unreachable_terrace_up", { -12, 0 }, { 0, 0 }),
  pair("terrace", "unreachable_terrace_across", { -12, -5 }, { 12, 5 }),
  pair("terrace", "terrace_along", { -12, -12 }, { -12, 12 }),
  -- the same steps with a ramp strip along y > 10
  pair("terrace_ramp", "terrace_ramp_up", { -12, 0 }, { 0, 5 }),
  pair("terrace_ramp", "terrace_ramp_across", { -12, -8 }, { 12, -8 }),
  -- a 3 m knife ridge with 50 deg flanks along x = 0
  pair("ridge", "unreachable_ridge_cross", { -10, 0 }, { 10, 0 }),
  pair("ridge", "unreachable_ridge_diag", { -10, -10 }, { 10, 10 }),
  pair("ridge", "ridge_along", { -8, -12 }, { -8, 12 }),
  -- the same ridge with a 4 m pass at y = 0
  pair("ridge_pass", "ridge_pass_cross", { -10, 0 }, { 10, 0 }),
  pair("ridge_pass", "ridge_pass_diag", { -10, 8 }, { 10, -8 }),
  pair("ridge60", "unreachable_ridge60", { -10, 3 }, { 10, -3 }),
  pair("ridge45_pass", "ridge45_pass_cross", { -12, -10 }, { 12, 10 }),
  -- boulder fields
  pair("boulders", "boulders_diag", { -12, -12 }, { 12, 12 }),
  pair("boulders", "boulders_anti", { 12, -12 }, { -12, 12 }),
  pair("boulders_dense", "boulders_dense_diag", { -12, -12 }, { 12, 12 }),
  pair("boulders_dense", "boulders_dense_anti", { 12, -12 }, { -12, 12 }),
  -- canopies from 1.2 m up
  pair("canopy", "canopy_under", { -10, 2 }, { 10, 2 }),
  pair("canopy_field", "canopy_field_diag", { -12, -12 }, { 12, 12 }),
  pair("canopy_field", "canopy_field_cross", { -12, 0 }, { 12, 0 }),
  -- starts 1.2 m from the terrain's edge (0.7 m from the fence)
  pair("flat", "edge_start_facing_in", { -13.8, 0 }, { 10, 0 }),
  pair("flat", "edge_start_along", { -13.8, -10 }, { -10, 10 }),
  pair("flat", "edge_start_facing_out", { 13.8, 3 }, { -10, 3 }, 0.0),
  pair("ring_wall", "unreachable_ring_wall", { -10, 0 }, { 8, 0 }),
  -- the paper's scenarios (scenarios/robustness.lua's drivable points)
  { scenario = "hills.lua", label = "hills_diag",
    set = { ["start.x"] = -12.5, ["start.y"] = -12.0, ["start.yaw"] = math.atan(26.5, 27.0),
            ["goal.x"] = 14.5, ["goal.y"] = 14.5 }, seeds = { 1, 2, 3 } },
  { scenario = "forest.lua", label = "forest_diag",
    set = { ["start.x"] = -18.8, ["start.y"] = -18.8, ["start.yaw"] = math.atan(37.6, 37.6),
            ["goal.x"] = 18.8, ["goal.y"] = 18.8 }, seeds = { 1, 2, 3 } },
}
-- real terrains (the rule above; the Moon's DEM has 2.4 m samples, so its points are judged on a
-- 5 m square on an 8 m grid); points kept: Mars yard 16 of 121, Verti-Bench world 5 7 of 225, the
-- Moon 60 of 81
local real = {
  { "marsyard2022", { -16, -12 }, { 16, 12 }, { -20, 0 }, { 16, -20 } },
  { "vertibench5", { -20, -24 }, { 4, 4 }, { -20, 24 }, { 24, -20 } },
  { "moon", { -24, -24 }, { 24, 24 }, { -24, 24 }, { 16, -24 } },
}
for _, r in ipairs(real) do
  runs[#runs + 1] = pair(r[1], r[1] .. "_a", r[2], r[3])
  runs[#runs + 1] = pair(r[1], r[1] .. "_b", r[4], r[5])
end
return { name = "hazards", runs = runs }
