-- The settings every hazard suite world shares (scenarios/hazards.lua): the suspended Scout, a
-- VLP-16, the alpha/beta validated for it, 300 s. The suite's pairs set start and goal.
return function(name, terrain)
  return {
    name = name,
    terrain = terrain,
    start = { x = -12, y = -12, yaw = 0 },
    goal = { x = 1, y = 0 },
    vehicle = { preset = "scout2", axle = "suspended" },
    lidar = "vlp16",
    planner = { mode = "hap", slope_max_deg = 35, slope_sum_max = 3.2 },
    limits = { sim_time_s = 300 },
  }
end
