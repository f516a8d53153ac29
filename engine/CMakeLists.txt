# hapsim::engine — terrain import and generation, the Bullet world, the vehicle, sensing, rigs.
# Depends on Bullet, assimp, Eigen, GDAL (rasters) and core (its MapView, the planner's view of the
# terrain, and Rng); never on the planner, Lua or GL.
add_library(hapsim_engine STATIC
  bounded_io.cpp
  elevation_map.cpp
  fp_env.cpp
  isolated.cpp
  convex_solid.cpp
  lidar.cpp
  map_fill.cpp
  monitor.cpp
  portable_libm.c
  ray_caster.cpp
  terrain_edit.cpp
  terrain_gen.cpp
  terrain_io.cpp
  terrain_raster.cpp
  terrain_shape.cpp
  terrain_stats.cpp
  rigs.cpp
  scene_check.cpp
  vehicle.cpp
  vehicle_sim.cpp
  version.cpp
  wheel_contact.cpp
  world.cpp
)
add_library(hapsim::engine ALIAS hapsim_engine)
hapsim_target_defaults(hapsim_engine)
target_link_libraries(hapsim_engine PUBLIC hapsim::core hapsim::bullet assimp::assimp Eigen3::Eigen)
# nlohmann_json: reading a glTF file's node graph before assimp does (engine/scene_check.h)
target_link_libraries(hapsim_engine PRIVATE embree GDAL::GDAL Threads::Threads nlohmann_json::nlohmann_json)
# the commit a build came from, for provenance() (at configure time)
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE HAPSIM_COMMIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS
                            "HAPSIM_COMMIT=\"${HAPSIM_COMMIT}\"")
# SLEEF (libsleef-dev) behind portable_libm.c: every program linking the engine gets sin, exp, pow,
# ... that give the same answers on every x86-64 CPU (docs/determinism.md).
target_include_directories(hapsim_engine SYSTEM PRIVATE ${SLEEF_INCLUDE_DIR})
target_link_libraries(hapsim_engine PUBLIC ${SLEEF_LIBRARY})
