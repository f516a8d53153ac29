hapsim_add_test(planner_tests
  costs_test.cpp
  feasibility_test.cpp
  follower_test.cpp
  geometry_test.cpp
  graph_test.cpp
  hap_test.cpp
  operating_area_test.cpp
  seen_mask_test.cpp
  params_doc_test.cpp
  planner_test.cpp
  tree_test.cpp
)
target_link_libraries(planner_tests PRIVATE hapsim::planner)

# Hand-made worlds and a kinematic closed loop (worlds.h), for the scenario and picture tests;
# their world type is the benches' (bench/shared).
add_library(hapsim_planner_testing STATIC worlds.cpp)
add_library(hapsim::planner_testing ALIAS hapsim_planner_testing)
hapsim_target_defaults(hapsim_planner_testing)
target_link_libraries(hapsim_planner_testing PUBLIC hapsim::planner hapsim::bench_shared)

# closed-loop scenarios on hand-made worlds, 20 seeds each
hapsim_add_test(planner_scenario_tests
  scenario_test.cpp
)
target_link_libraries(planner_scenario_tests PRIVATE hapsim::planner_testing)
