hapsim_add_test(core_tests
  draw_list_test.cpp
  grid_map_test.cpp
  hash_test.cpp
  outcome_test.cpp
  process_test.cpp
  rng_test.cpp
  stats_test.cpp
)
target_link_libraries(core_tests PRIVATE hapsim::core)
