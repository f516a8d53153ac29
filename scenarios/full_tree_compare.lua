-- HAP vs Full Tree (the paper's Fig. 6): the hills scenario (scenario 1, as in Fig. 5) with both
-- planner modes, 5 seeds each. Compare planner_bytes_peak, tree_nodes_created and the
-- planner.csv curves (planner_bytes, tree_nodes_created over time) per run.
return {
  name = "full_tree_compare",
  grid = {
    scenarios = { "hills.lua" },
    params = { ["planner.mode"] = { "hap", "full_tree" } },
    seeds = { 1, 2, 3, 4, 5 },
  },
}
