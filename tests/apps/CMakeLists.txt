# CLI contract tests: run the real hapsim binary and check exit codes and output.
hapsim_add_test(cli_tests
  cli_demo_test.cpp
  cli_raster_test.cpp
  cli_terrain_test.cpp
  cli_test.cpp
  cli_tilt_test.cpp
  cli_runner.cpp
)
add_dependencies(cli_tests hapsim)
# GDAL writes the test rasters (tests/engine/raster_test_util.h).
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GDAL::GDAL)
