# Renderer and report tests: headless (no DISPLAY; Mesa llvmpipe on CI).
hapsim_add_test(render_tests
  renderer_test.cpp
)
target_link_libraries(render_tests PRIVATE hapsim::render)
