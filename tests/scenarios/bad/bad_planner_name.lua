-- expect: scenario.planner.name = "happ": expected one of hap, full_tree, hap_local, hap_no_bubbles, hap_endpoint_slope, greedy_local, oracle, example_straight
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  planner = { name = "happ" },
}
