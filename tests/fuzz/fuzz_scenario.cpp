// Fuzz target `scenario`: Lua text -> the sandbox -> the scenario schema (readScenarioString),
// with no terrain built and nothing run. Bad input must end in hapsim::InputError.

#include <cstdint>
#include <string>

#include "core/input_error.h"
#include "scenarios/scenario.h"

namespace {

// a budget small enough that an endless loop costs a fraction of a second, large enough for
// any scenario table
constexpr long kInstructionBudget = 2'000'000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string code(reinterpret_cast<const char*>(data), size);
  try {
    // no lib/ folder: require() must fail cleanly
    (void)hapsim::scenarios::readScenarioString(code, "fuzz.lua", "/nonexistent",
                                                kInstructionBudget);
  } catch (const hapsim::InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
