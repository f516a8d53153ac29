# Compile settings shared by every hapsim target.
#
# Floating point is pinned for bit-identical runs across processes: no FMA contraction in our code
# (Bullet's inline math compiles into it); never the fast-math or native-architecture flags.

function(hapsim_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(HAPSIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # headers are included as "planner/hap.h": the source tree, or include/hapsim once installed
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hapsim>)
endfunction()

if(HAPSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HAPSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HAPSIM_FUZZ needs clang (CXX=clang++ CC=clang); scripts/fuzz.sh sets it")
  endif()
  # every library gets the fuzzer's coverage hooks; only the targets link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Applies to every translation unit, our own and the tests'.
add_compile_options(-ffp-contract=off)
