# A program of your own that uses hapsim's planner from an installed hapsim:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/prefix && cmake --build build && build/plan
# The planner component needs Eigen only: no Bullet, Lua or GL.
cmake_minimum_required(VERSION 3.25)
project(planner_only LANGUAGES CXX)

find_package(hapsim 0.1 REQUIRED COMPONENTS planner)

add_executable(plan main.cpp)
target_compile_features(plan PRIVATE cxx_std_20)
target_link_libraries(plan PRIVATE hapsim::planner)
