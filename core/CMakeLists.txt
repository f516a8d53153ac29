# hapsim::core — helpers every layer shares: hashing, units, statistics, child processes, InputError,
# the outcome names, the thread CPU clock (for measurements only), the seeded Rng, the terrain
# window the planner sees (MapView, and GridMap, a plain one) and the DrawList scene render/ draws.
# Depends on Eigen, the C++ standard library and POSIX only (never Bullet, assimp, Lua, GL, GDAL or
# another hapsim module).
add_library(hapsim_core STATIC
  draw_list.cpp
  grid_map.cpp
  outcome.cpp
  process.cpp
  stats.cpp
)
add_library(hapsim::core ALIAS hapsim_core)
hapsim_target_defaults(hapsim_core)
target_link_libraries(hapsim_core PUBLIC Eigen3::Eigen)
