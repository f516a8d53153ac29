-- Hazard suite world (scenarios/hazards.lua): vertical 0.5 m steps up to a plateau at x in [-3, 3] (z 1 m) and down again; no ramp
return {
  name = "terrace",
  terrain = { generate = { kind = "terrace", size = 30, steps = 2, step_height = 0.5 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
