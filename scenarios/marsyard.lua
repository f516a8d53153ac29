-- A real DEM: HAP crosses a 24 x 24 m crop of the ERC 2022 Mars Yard (European Rover Challenge)
-- from its north-west corner, between rock bumps and over a ridge line, to the south-east
-- (0.46-2.96 m, slope median 9 deg). The crop is committed (assets/terrain/marsyard_crop.tif, MIT,
-- see marsyard_crop.LICENSE); it is the float GeoTIFF of LeoRover/leo_simulator
-- (leo_gazebo_worlds/models/marsyard2022_terrain/dem/marsyard2022_terrain_hm.tif, 50 x 50 m,
-- 257 x 257 pixels of 0.1946 m, NoData 0), cut with gdal_translate -srcwin 36 67 124 124.
-- The same ground straight from the whole file is
--   terrain = { file = ".../marsyard2022_terrain_hm.tif",
--               region = { x_min = -18, y_min = -12.15, x_max = 6.12, y_max = 11.96 } },
-- in that file's own frame (its centre at 0, 0): add (-5.934, -0.097) to start and goal below.
-- (Same ground, but not the same run: the robot's map cells align to world coordinates, so a
-- shifted frame gives other maps and decisions.) Seed 1 reaches the goal at 25.0 s of sim time
-- (tests/golden/runs.tsv).
return {
  name = "marsyard",
  seed = 1,
  terrain = { file = "../assets/terrain/marsyard_crop.tif" },
  start = { x = -9.5, y = 8.5, yaw = 0.0 },
  goal = { x = 5.0, y = -2.0 },
  goal_tolerance = 0.5,
  vehicle = "scout2",
  lidar = "vlp16",
  planner = { mode = "hap", slope_max_deg = 20 },
  limits = { sim_time_s = 200 },
}
