// The `sim` table: valid inside the run's callbacks only.

#include "scenarios/lua_sim_api.h"

#include <gtest/gtest.h>
#include <lua.hpp>

#include "core/input_error.h"
#include "scenarios/lua_state.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::scenarios {
namespace {

TEST(LuaSimApi, ASimKeptPastTheRunRefusesToBeUsed) {
  Scenario sc = loadScenarioString(R"(
kept = nil
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 0, y = 0 }, goal = { x = 2, y = 0 },
  limits = { sim_time_s = 0.3 },
  on_start = function(sim) kept = sim; sim.log("t0", sim.time()) end,
}
)",
                                   "keep.lua", ".");
  const RunRecord rec = runScenario(sc);
  EXPECT_TRUE(rec.result["log"].contains("t0"));  // it worked inside the callback
  lua_State* L = sc.lua->L();
  lua_getglobal(L, "kept");
  ASSERT_EQ(lua_type(L, -1), LUA_TTABLE);
  lua_getfield(L, -1, "time");
  lua_remove(L, -2);
  try {
    sc.lua->call(0, 1);
    FAIL() << "sim.time() ran after the run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the run has ended"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapsim::scenarios
