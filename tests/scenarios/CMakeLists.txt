# Scenario scripts through the real hapsim binary: the bad-input corpus, callbacks, determinism.
hapsim_add_test(scenarios_tests
  bad_scenarios_test.cpp
  benchmark_test.cpp
  cluster_test.cpp
  drive_session_test.cpp
  lua_sim_api_test.cpp
  lua_state_test.cpp
  output_folder_test.cpp
  planner_trace_test.cpp
  raster_scenario_test.cpp
  run_test.cpp
  scenario_schema_test.cpp
  sweep_test.cpp
  tick_worker_test.cpp
  validate_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/apps/cli_runner.cpp
)
add_dependencies(scenarios_tests hapsim)
# GDAL writes the test rasters (tests/engine/raster_test_util.h).
target_link_libraries(scenarios_tests PRIVATE hapsim::scenarios nlohmann_json::nlohmann_json GDAL::GDAL)
target_compile_definitions(scenarios_tests PRIVATE HAPSIM_BAD_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/bad")
