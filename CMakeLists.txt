cmake_minimum_required(VERSION 3.25)
project(hapsim VERSION 0.1.0 LANGUAGES C CXX)

# hapsim: a History-Aware Planner (HAP) simulator on Bullet, assimp, Lua and EGL.
# One library target per top-level folder, each with a hapsim:: alias.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HAPSIM_WERROR "Treat warnings as errors (CI)" OFF)
option(HAPSIM_SANITIZE "Build with address + undefined sanitizers" OFF)
option(HAPSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HAPSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer targets (tests/fuzz, docs/testing.md): clang only, in a build folder of their own
# (scripts/fuzz.sh); builds the libraries they need with fuzzer, address and undefined
# instrumentation, and nothing else.
option(HAPSIM_FUZZ "Build the libFuzzer targets instead of the product (clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HapsimDefaults)

# Dependencies, all from Debian's archive (scripts/setup.sh installs them).
find_package(Eigen3 3.4 REQUIRED CONFIG)
# Debian's BulletConfig.cmake is broken (relative include paths): use CMake's FindBullet module.
find_package(Bullet REQUIRED MODULE)
find_package(assimp REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(Lua 5.4 EXACT REQUIRED)
# Embree 3 (libembree-dev): the LiDAR's ray caster (lidar-measurements.md); imported target `embree`.
find_package(embree 3 REQUIRED CONFIG)
# GDAL (libgdal-dev): raster terrains, heightmap images and DEMs (docs/terrain.md); target GDAL::GDAL.
find_package(GDAL 3 REQUIRED)
# SLEEF (libsleef-dev): the CPU-independent libm behind engine/portable_libm.c.
find_path(SLEEF_INCLUDE_DIR sleef.h REQUIRED)
find_library(SLEEF_LIBRARY sleef REQUIRED)

add_library(hapsim_bullet INTERFACE)
target_include_directories(hapsim_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(hapsim_bullet INTERFACE ${BULLET_LIBRARIES})
add_library(hapsim::bullet ALIAS hapsim_bullet)

add_subdirectory(core)
add_subdirectory(planner)
add_subdirectory(engine)
add_subdirectory(scenarios)
if(HAPSIM_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(render)
add_subdirectory(bench)
add_subdirectory(apps)
# `cmake --install`, hapsimConfig.cmake and the .deb (docs/install.md)
include(HapsimInstall)

if(HAPSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(HAPSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
