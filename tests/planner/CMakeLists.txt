hapsim_add_test(planner_tests
  grid_map_test.cpp
)
target_link_libraries(planner_tests PRIVATE hapsim::planner)
