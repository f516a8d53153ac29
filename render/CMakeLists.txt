# hapsim::render — headless EGL top-down pictures, PNG frames, video and the HTML report.
# The only module that includes GL/EGL headers. Depends on core/ (its DrawList, Eigen only), never
# on planner/ or engine/.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)

add_library(hapsim_render STATIC
  chrome.cpp
  colormap.cpp
  egl_context.cpp
  font.cpp
  frame_cache.cpp
  gl_backend.cpp
  image.cpp
  layers.cpp
  layout.cpp
  output.cpp
  picture.cpp
  report.cpp
  renderer.cpp
  run_folder.cpp
  tessellate.cpp
  validation_report.cpp
)
add_library(hapsim::render ALIAS hapsim_render)
hapsim_target_defaults(hapsim_render)
target_link_libraries(hapsim_render
  PUBLIC hapsim::core Eigen3::Eigen
  PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG PkgConfig::ISAL Freetype::Freetype nlohmann_json::nlohmann_json Threads::Threads)
