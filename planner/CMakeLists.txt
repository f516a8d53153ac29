# hapsim::planner — the History-Aware Planner. Depends on Eigen and hapsim::core only (never Bullet,
# Lua, GL, engine).
add_library(hapsim_planner STATIC
  costs.cpp
  draw_planner.cpp
  example_planner.cpp
  feasibility.cpp
  follower.cpp
  graph.cpp
  greedy_planner.cpp
  hap.cpp
  hap_planner.cpp
  hazards.cpp
  operating_area.cpp
  oracle.cpp
  params.cpp
  registry.cpp
  seen_mask.cpp
  spatial_hash.cpp
  tree.cpp
)
add_library(hapsim::planner ALIAS hapsim_planner)
hapsim_target_defaults(hapsim_planner)
target_link_libraries(hapsim_planner PUBLIC hapsim::core Eigen3::Eigen)
