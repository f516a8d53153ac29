-- expect: unknown key 'scenario.goal_tolerence'
return {
  terrain = { file = "../../../assets/terrain/hills.ply" },
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
  goal_tolerence = 0.5,
}
