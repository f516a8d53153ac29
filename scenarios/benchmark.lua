-- A small benchmark suite (`hapsim benchmark scenarios/benchmark.lua`): every planner of the
-- registry but the docs' example, on six crossings of the paper's two scenarios, two seeds each.
-- The start/goal points are the robustness sweep's drivable-ground points
-- (scenarios/robustness.lua says how they were chosen); the robot starts facing its goal.
-- Every run also records oracle_length_m, the shortest feasible path on the true terrain, so
-- SPL and the path ratio compare every planner with the same yardstick.

-- a task from start (sx, sy) to goal (gx, gy) on `scenario`
local function task(name, scenario, sx, sy, gx, gy)
  return {
    name = name,
    scenario = scenario,
    set = {
      ["start.x"] = sx, ["start.y"] = sy, ["start.yaw"] = math.atan(gy - sy, gx - sx),
      ["goal.x"] = gx, ["goal.y"] = gy,
    },
  }
end

return {
  name = "benchmark",
  planners = {
    "hap", "full_tree", "hap_local", "hap_no_bubbles", "hap_endpoint_slope", "greedy_local",
    "oracle",
  },
  seeds = { 1, 2 },
  set = { ["limits.sim_time_s"] = 300 },
  tasks = {
    task("hills_cross", "hills.lua", -14.5, -0.5, 13.5, 6.5),
    task("hills_diag", "hills.lua", -12.5, -12.0, 14.5, 14.5),
    task("hills_mid", "hills.lua", -11.5, 0.0, 13.5, 0.0),
    task("forest_cross", "forest.lua", -18.8, -18.8, 18.8, 18.8),
    task("forest_mid", "forest.lua", -14.8, -2.5, 18.8, 0.0),
    task("forest_anti", "forest.lua", -18.8, 18.8, 18.8, -18.8),
  },
}
