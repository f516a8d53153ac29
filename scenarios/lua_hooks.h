#pragma once
// LuaHooks: the ScenarioHooks of a scenario script, which calls its on_start, on_tick and
// on_event functions with a `sim` table (scenarios/lua_sim_api.h) and each event as a table.

#include "scenarios/lua_state.h"
#include "scenarios/scenario_hooks.h"

namespace hapsim::scenarios {

class LuaHooks : public ScenarioHooks {
 public:
  /// The callbacks are registry refs of `lua` (-1: the script has none); `lua` must outlive this.
  LuaHooks(LuaState& lua, int on_start, int on_tick, int on_event)
      : lua_(lua), on_start_(on_start), on_tick_(on_tick), on_event_(on_event) {}

  void start(SimControl& sim) override;
  void tick(SimControl& sim, double t) override;
  void event(SimControl& sim, const RunEvent& event) override;
  void ended() override;

 private:
  // calls the callback `ref` with (sim, <extra_args already on the stack>)
  void call(int ref, SimControl& sim, int extra_args);

  LuaState& lua_;
  int on_start_, on_tick_, on_event_;
};

}  // namespace hapsim::scenarios
