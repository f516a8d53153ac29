-- expect: too_many_obstacles.lua:8: scenario.terrain.obstacles = <table>: expected at most 32766 obstacles (a LiDAR ray's target is 16 bits), not 40000
-- A LiDAR ray's target is 16 bits wide: more obstacles than that are refused at load.
local list = {}
for i = 1, 40000 do
  list[i] = { kind = "cylinder", x = (i % 200) - 100, y = (i // 200) - 100, radius = 0.1 }
end
return {
  terrain = { generate = { kind = "flat", size = 250, resolution = 0.5 }, obstacles = list },
  start = { x = 0.5, y = 0.5 }, goal = { x = 8, y = 0.5 },
}
