hapsim_add_test(engine_tests
  isolated_test.cpp
  rigs_test.cpp
  vehicle_sim_test.cpp
  vehicle_test.cpp
  wheel_contact_test.cpp
)
target_link_libraries(engine_tests PRIVATE hapsim::engine)

# Terrain: loaders (meshes, rasters), generator, crop and scale, Bullet shapes (own executable, so it builds apart
# from the vehicle's).
hapsim_add_test(terrain_tests
  bounded_io_test.cpp
  terrain_edit_test.cpp
  terrain_gen_test.cpp
  terrain_io_test.cpp
  terrain_raster_test.cpp
  terrain_shape_test.cpp
)
# GDAL writes the test rasters (tests/engine/raster_test_util.h).
target_link_libraries(terrain_tests PRIVATE hapsim::engine GDAL::GDAL)

# Sensing: the LiDAR and the elevation map.
hapsim_add_test(sensing_tests
  convex_solid_test.cpp
  elevation_map_test.cpp
  lidar_test.cpp
  map_fill_test.cpp
)
target_link_libraries(sensing_tests PRIVATE hapsim::engine hapsim::bench_shared)
