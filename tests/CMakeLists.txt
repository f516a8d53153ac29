# Tests mirror the source folders. Every test links GTest::gtest_main and is discovered by ctest.

function(hapsim_add_test name)
  add_executable(${name} ${ARGN})
  hapsim_target_defaults(${name})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE HAPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HAPSIM_BINARY="$<TARGET_FILE:hapsim>")
  # scratch folders under this build (testing::TempDir()), never another build's or an older
  # binary's leftovers in /tmp
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_BINARY_DIR}/test-tmp/")
endfunction()

add_subdirectory(planner)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(apps)
add_subdirectory(scenarios)

# Layering: planner/ sees Eigen only; engine/ never sees Lua or GL (DESIGN §2).
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
