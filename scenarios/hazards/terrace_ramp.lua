-- Hazard suite world (scenarios/hazards.lua): the same steps, with a 4.8 deg ramp strip along y > 10
return {
  name = "terrace_ramp",
  terrain = { generate = { kind = "terrace", size = 30, steps = 2, step_height = 0.5, ramp_width = 5 } },
  start = { x = -12, y = -12, yaw = 0 },  -- every pair of the suite sets start and goal
  goal = { x = 1, y = 0 },
  vehicle = { preset = "scout2", axle = "suspended" },
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
  limits = { sim_time_s = 300 },
}
