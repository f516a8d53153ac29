-- Robustness (the paper's Fig. 7): many start/goal pairs on each scenario, 3 seeds each.
--
-- How the pairs are chosen (not to pass): on each terrain, the same geometric pattern — the four
-- corners and the four edge midpoints of a square inset from the terrain's edge (hills: 13.5 m
-- of its 16.2 m half size; forest: 18.8 m of 21.9 m) — gives ten pairs: the two diagonals both
-- ways, the two edge-midpoint crossings both ways, and two corner-to-far-edge-midpoint legs. Every
-- pair is at least 19 m apart; the robot starts facing its goal. No point was moved after a run.
local function pairs_on(scenario, tag, a)
  local corner = { { -a, -a }, { a, a }, { -a, a }, { a, -a } }
  local mid = { { -a, 0 }, { a, 0 }, { 0, -a }, { 0, a } }
  local legs = {
    { corner[1], corner[2] }, { corner[2], corner[1] }, { corner[3], corner[4] }, { corner[4], corner[3] },
    { mid[1], mid[2] }, { mid[2], mid[1] }, { mid[3], mid[4] }, { mid[4], mid[3] },
    { corner[1], mid[4] }, { corner[4], mid[1] },
  }
  local runs = {}
  for i, leg in ipairs(legs) do
    local s, g = leg[1], leg[2]
    runs[#runs + 1] = {
      scenario = scenario,
      label = string.format("%s%02d", tag, i),
      set = {
        ["start.x"] = s[1], ["start.y"] = s[2],
        ["start.yaw"] = math.atan(g[2] - s[2], g[1] - s[1]),
        ["goal.x"] = g[1], ["goal.y"] = g[2],
      },
      seeds = { 1, 2, 3 },
    }
  end
  return runs
end

local runs = {}
for _, r in ipairs(pairs_on("hills.lua", "hills", 13.5)) do runs[#runs + 1] = r end
for _, r in ipairs(pairs_on("forest.lua", "forest", 18.8)) do runs[#runs + 1] = r end
return { name = "robustness", runs = runs }
