# Renderer and report tests: headless (no DISPLAY; Mesa llvmpipe on CI).
hapsim_add_test(render_tests
  planner_picture_test.cpp
  renderer_test.cpp
  report_test.cpp
)
find_package(ZLIB REQUIRED)  # the PNG tests inflate IDAT data with zlib itself
target_link_libraries(render_tests PRIVATE hapsim::render hapsim::planner_testing ZLIB::ZLIB)

# The render side of the CLI (the real hapsim binary).
hapsim_add_test(render_cli_tests
  cli_render_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/apps/cli_runner.cpp
)
add_dependencies(render_cli_tests hapsim)
target_link_libraries(render_cli_tests PRIVATE hapsim::render nlohmann_json::nlohmann_json)

# The renderer's CPU side (layout, tessellation, frame cache arithmetic): no GL context needed.
hapsim_add_test(render_geometry_tests
  geometry_test.cpp
)
target_link_libraries(render_geometry_tests PRIVATE hapsim::render)
