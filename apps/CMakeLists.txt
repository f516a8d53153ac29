# The hapsim command-line tool: a thin layer over the libraries. Each command lives in its own file.
add_executable(hapsim
  hapsim/assets.cpp
  hapsim/batch.cpp
  hapsim/bullet_zones.cpp
  hapsim/cmd_bench_lidar.cpp
  hapsim/cmd_benchmark.cpp
  hapsim/cmd_bench_loop.cpp
  hapsim/cmd_bench_oracle.cpp
  hapsim/cmd_bench_physics.cpp
  hapsim/cmd_bench_planner.cpp
  hapsim/cmd_bench_render.cpp
  hapsim/cmd_demo.cpp
  hapsim/cmd_report.cpp
  hapsim/render_run.cpp
  hapsim/cmd_run.cpp
  hapsim/cmd_sweep.cpp
  hapsim/run_output.cpp
  hapsim/cmd_terrain.cpp
  hapsim/cmd_tilt.cpp
  hapsim/cmd_validate.cpp
  hapsim/main.cpp
  hapsim/process.cpp
)
hapsim_target_defaults(hapsim)
# Data: next to an installed binary (bin/../share/hapsim), else this source tree (apps/hapsim/assets.h).
file(RELATIVE_PATH hapsim_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/hapsim)
target_compile_definitions(hapsim PRIVATE HAPSIM_DEFAULT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
                                          HAPSIM_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
                                          HAPSIM_DATA_FROM_BIN="${hapsim_data_from_bin}")
target_link_libraries(hapsim PRIVATE hapsim::core hapsim::scenarios hapsim::engine hapsim::planner hapsim::planner_testing hapsim::render CLI11::CLI11 nlohmann_json::nlohmann_json)
