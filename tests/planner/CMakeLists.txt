hapsim_add_test(planner_tests
  costs_test.cpp
  feasibility_test.cpp
  follower_test.cpp
  geometry_test.cpp
  graph_test.cpp
  grid_map_test.cpp
  hap_test.cpp
  params_doc_test.cpp
  planner_test.cpp
  tree_test.cpp
)
target_link_libraries(planner_tests PRIVATE hapsim::planner)

# closed-loop scenarios on hand-made worlds, 20 seeds each
hapsim_add_test(planner_scenario_tests
  scenario_test.cpp
)
target_link_libraries(planner_scenario_tests PRIVATE hapsim::planner_testing)
