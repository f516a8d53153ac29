# hapsim::bench_shared: scenario builders that benches and tests both use (shared/), from product
# code only: the planner's synthetic worlds and scripted drive, sensing setups.
add_library(hapsim_bench_shared STATIC
  shared/planner_world.cpp
  shared/sensing.cpp
)
add_library(hapsim::bench_shared ALIAS hapsim_bench_shared)
hapsim_target_defaults(hapsim_bench_shared)
target_link_libraries(hapsim_bench_shared PUBLIC hapsim::planner hapsim::engine)

# hapsim::bench: the benchmarks behind `hapsim bench ...` (bench.h), one file each; the command
# (apps/hapsim/cmd_bench.cpp) parses the flags and prints.
add_library(hapsim_bench STATIC
  bullet_zones.cpp
  lidar.cpp
  loop.cpp
  oracle.cpp
  physics.cpp
  planner.cpp
  render.cpp
)
add_library(hapsim::bench ALIAS hapsim_bench)
hapsim_target_defaults(hapsim_bench)
target_link_libraries(hapsim_bench
  PUBLIC hapsim::scenarios nlohmann_json::nlohmann_json
  PRIVATE hapsim::bench_shared hapsim::render hapsim::run_pictures hapsim::bullet)

# Google Benchmark micro-benchmarks, when built (HAPSIM_BUILD_BENCH): none yet.
