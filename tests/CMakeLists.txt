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

add_subdirectory(core)
add_subdirectory(planner)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(apps)
add_subdirectory(scenarios)

# Layering: core/ sees no other module; planner/ sees Eigen and core only; engine/ never sees the
# planner, Lua or GL; render/ sees core only of hapsim (README.md, "Layers").
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)

# libm answers that do not depend on the CPU (engine/portable_libm.c), Bullet's calls included.
add_executable(libm_probe determinism/libm_probe.cpp)
hapsim_target_defaults(libm_probe)
target_link_libraries(libm_probe PRIVATE hapsim::engine)
add_test(NAME determinism_libm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/determinism/libm.sh
                                       $<TARGET_FILE:libm_probe> $<TARGET_FILE:hapsim>)
set_tests_properties(determinism_libm PROPERTIES LABELS determinism)

# Determinism across CPUs, simulated on this one: Embree ISAs, glibc hwcaps masks, ASLR, working
# directory (docs/determinism.md). 15 s of sim per variant: the shortest that tells Embree's own
# ranges under two ISAs apart.
foreach(scenario demo forest marsyard)
  add_test(NAME determinism_cross_cpu_${scenario}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/determinism/cross_cpu.sh $<TARGET_FILE:hapsim>
                   ${PROJECT_SOURCE_DIR} 15 scenarios/${scenario}.lua)
  set_tests_properties(determinism_cross_cpu_${scenario} PROPERTIES LABELS determinism)
endforeach()

# Golden runs: every shipped single-run scenario and a few robustness-sweep runs give the outcome,
# sim time and trajectory_hash in tests/golden/runs.tsv.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/golden/runs.tsv golden_lines REGEX "^[a-z]")
foreach(line IN LISTS golden_lines)
  string(REGEX MATCH "^[^\t]+" id "${line}")
  add_test(NAME golden_${id} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/check.sh
                                     $<TARGET_FILE:hapsim> ${PROJECT_SOURCE_DIR} ${id})
  set_tests_properties(golden_${id} PROPERTIES LABELS golden)
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/golden/runs.tsv)

# Installing (docs/install.md): `cmake --install` into a scratch prefix under this build, the
# planner example and a consumer of every exported target built against it; the .deb checked
# with dpkg-deb and lintian, its hapsim run on its own data.
add_test(NAME install_prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install.sh
                                     ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME install_deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb.sh
                                  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_prefix install_deb PROPERTIES LABELS install)

# Every kind of HTML page hapsim writes, opened in headless Chromium: images load, no console
# errors, links lead somewhere; screenshots in test-tmp/browser/shots (scripts/browser_check.py).
add_test(NAME browser_pages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/check.sh
                                    $<TARGET_FILE:hapsim> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(browser_pages PROPERTIES LABELS browser)

# A real one-node Slurm cluster (munged, slurmctld, slurmd on 127.0.0.1, as root): a sweep and a
# validate split into array jobs with --shard env and merged by an afterany job, and GNU parallel
# shards, each equal to a one-machine run (scripts/slurm-smoke.sh, docs/cluster.md).
add_test(NAME cluster_slurm_smoke
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-smoke.sh $<TARGET_FILE:hapsim>
                 ${CMAKE_BINARY_DIR}/test-tmp/slurm-smoke)
set_tests_properties(cluster_slurm_smoke PROPERTIES LABELS "cluster;slurm" TIMEOUT 420
                     PROCESSORS 2)
