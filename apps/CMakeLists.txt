# The bridge between a run and its pictures (hapsim/render_run.h): the commands that write run
# folders and the render bench (bench/render.cpp) share it.
add_library(hapsim_run_pictures STATIC hapsim/render_run.cpp)
add_library(hapsim::run_pictures ALIAS hapsim_run_pictures)
hapsim_target_defaults(hapsim_run_pictures)
target_link_libraries(hapsim_run_pictures PUBLIC hapsim::scenarios hapsim::render CLI11::CLI11 nlohmann_json::nlohmann_json)

# The hapsim command-line tool: a thin layer over the libraries. Each command lives in its own file.
add_executable(hapsim
  hapsim/assets.cpp
  hapsim/batch.cpp
  hapsim/cmd_bench.cpp
  hapsim/cmd_benchmark.cpp
  hapsim/cmd_demo.cpp
  hapsim/cmd_report.cpp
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
target_link_libraries(hapsim PRIVATE hapsim::core hapsim::scenarios hapsim::engine hapsim::planner hapsim::render hapsim::run_pictures hapsim::bench CLI11::CLI11 nlohmann_json::nlohmann_json)
