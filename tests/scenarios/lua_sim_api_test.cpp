// The `sim` table: valid inside the run's callbacks only. And the hooks a run calls, which need
// no Lua: C++ ones get the same calls and events.

#include "scenarios/lua_sim_api.h"

#include <gtest/gtest.h>
#include <lua.hpp>

#include <algorithm>
#include <memory>
#include <vector>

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

// hooks in plain C++: they count the calls, keep the events and stop the run after 1 s
class RecordingHooks : public ScenarioHooks {
 public:
  void start(SimControl&) override { ++starts; }
  void tick(SimControl& sim, double t) override {
    ++ticks;
    if (t > 1.0) sim.stop_outcome = Outcome::stuck;
  }
  void event(SimControl&, const RunEvent& e) override { events.push_back(e); }
  void ended() override { ++ends; }

  int starts = 0, ticks = 0, ends = 0;
  std::vector<RunEvent> events;
};

TEST(ScenarioHooks, TheLoopCallsCppHooksWithItsEventsAsStructs) {
  Scenario sc = loadScenarioString(R"(
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 0, y = 0 }, goal = { x = 4, y = 0 },
  limits = { sim_time_s = 5 },
}
)",
                                   "hooks.lua", ".");
  auto hooks = std::make_unique<RecordingHooks>();
  const RecordingHooks& h = *hooks;
  sc.hooks = std::move(hooks);
  const RunRecord rec = runScenario(sc);
  EXPECT_EQ(rec.outcome, Outcome::stuck);
  EXPECT_EQ(h.starts, 1);
  EXPECT_GE(h.ticks, 5);  // every 0.1 s from the end of the settle (0.5 s) to the stop
  EXPECT_EQ(h.ends, 1);
  // the same events as events.jsonl, one line each, the outcome last
  ASSERT_FALSE(h.events.empty());
  EXPECT_EQ(static_cast<size_t>(std::count(rec.events_jsonl.begin(), rec.events_jsonl.end(), '\n')),
            h.events.size());
  const RunEvent& last = h.events.back();
  EXPECT_EQ(last.type, "outcome");
  const std::pair<std::string, RunEvent::Value> outcome{"outcome", std::string("stuck")};
  EXPECT_NE(std::find(last.fields.begin(), last.fields.end(), outcome), last.fields.end());
}

}  // namespace
}  // namespace hapsim::scenarios
