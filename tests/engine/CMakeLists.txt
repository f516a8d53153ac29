hapsim_add_test(engine_tests
  hash_test.cpp
  rigs_test.cpp
  vehicle_test.cpp
)
target_link_libraries(engine_tests PRIVATE hapsim::engine)
