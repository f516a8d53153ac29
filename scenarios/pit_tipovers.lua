-- One hazard-suite pair over twelve seeds: `unreachable_pits_rolling_floor` of
-- scenarios/hazards.lua (a 3 m deep pit in rolling ground, the goal on its floor). About one run in
-- four tips over at the rim on it, too rare for a 3-seed suite to count; compare two variants here
-- (docs/planner.md "How much a sweep can tell", docs/performance.md):
--
--   hapsim sweep scenarios/pit_tipovers.lua --jobs 2
--   hapsim sweep scenarios/pit_tipovers.lua --jobs 2 --set vehicle.wheel_contact=analytic --out runs/pits-an

local s, g = { -10, 0 }, { 0, 0 }
return {
  name = "pit_tipovers",
  runs = { {
    scenario = "hazards/pits_rolling.lua",
    label = "unreachable_pits_rolling_floor",
    set = {
      ["start.x"] = s[1], ["start.y"] = s[2],
      ["start.yaw"] = math.atan(g[2] - s[2], g[1] - s[1]),
      ["goal.x"] = g[1], ["goal.y"] = g[2],
    },
    seeds = { 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 },
  } },
}
