# libFuzzer targets (HAPSIM_FUZZ=ON, clang): scripts/fuzz.sh builds and runs them, seeded from
# tests/fuzz/corpus/<target>/. docs/testing.md says what each one covers.

function(hapsim_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  hapsim_target_defaults(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
endfunction()

hapsim_add_fuzzer(scenario hapsim::scenarios)
hapsim_add_fuzzer(mesh hapsim::engine)
hapsim_add_fuzzer(raster hapsim::engine)
