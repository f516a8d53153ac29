-- expect: scenario.planner.mode = "greedy": expected one of hap, full_tree
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  planner = { mode = "greedy" },
}
