# hapsim::planner — the History-Aware Planner. Depends on Eigen only (never Bullet, Lua, GL, engine).
add_library(hapsim_planner STATIC
  grid_map.cpp
)
add_library(hapsim::planner ALIAS hapsim_planner)
hapsim_target_defaults(hapsim_planner)
target_link_libraries(hapsim_planner PUBLIC Eigen3::Eigen)
