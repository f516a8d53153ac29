-- expect: bad_generate_field.lua:4: scenario.terrain.generate.angle_deg = 0: expected a number in (0, 89] deg
return {
  terrain = { generate = { kind = "knife_ridge",
                           angle_deg = 0 } },
  start = { x = -8, y = 0 }, goal = { x = 8, y = 0 },
}
