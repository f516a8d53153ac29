#include "scenarios/planner_schema.h"

#include <lua.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/input_error.h"
#include "planner/registry.h"
#include "scenarios/lua_state.h"
#include "scenarios/table_reader.h"

namespace hapsim::scenarios {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ranges here only keep the numbers sane for the reader; the params' validate() is the authority
void readBudget(TableReader& t, planner::Budget& b) {
  long long v = 0;
  if (t.integer("iterations", v, 0, 1'000'000)) b.iterations = static_cast<int>(v);
  if (t.integer("rewire_random", v, 0, 1'000'000)) b.rewire_random = static_cast<int>(v);
  if (t.integer("rewire_root", v, 0, 1'000'000)) b.rewire_root = static_cast<int>(v);
  t.finish();
}

// every row of `table` that Lua sets, with the row's reader range and unit; validate() then
// applies the row's valid range
template <class P>
void readFields(TableReader& t, const std::vector<planner::ParamField<P>>& table, P& p) {
  using planner::FieldKind;
  for (const planner::ParamField<P>& f : table) {
    if (f.flags & planner::kFieldNotInLua) continue;
    switch (f.kind) {
      case FieldKind::number:
        // β = "inf" switches the sum check off (the reference code's endpoint-only ablation)
        if ((f.flags & planner::kFieldInfString) && t.type(f.name) == LUA_TSTRING) {
          std::string inf;
          if (t.choice(f.name, inf, {"inf"})) p.*f.number = kInf;
        } else {
          t.number(f.name, p.*f.number, f.read_lo, f.read_hi, f.unit);
        }
        if (f.flags & planner::kFieldDegreeAlias) {  // a slope ratio, or in degrees
          const std::string key = std::string(f.name) + "_deg";
          double deg = 0;
          if (t.number(key.c_str(), deg, 0, 89, "deg")) p.*f.number = planner::slopeFromDeg(deg);
        }
        break;
      case FieldKind::integer: {
        long long v = 0;
        if (t.integer(f.name, v, static_cast<long long>(f.read_lo),
                      static_cast<long long>(f.read_hi)))
          p.*f.integer = static_cast<int>(v);
        break;
      }
      case FieldKind::boolean:
        t.boolean(f.name, p.*f.boolean);
        break;
      case FieldKind::choice: {
        std::string s;
        if (t.string(f.name, s) && !f.set_choice(p, s))
          t.fail(f.name, std::string("one of ") + f.choices);
        break;
      }
    }
  }
}

// "<field> = <value>: expected ..." from validate() -> file:line of that field
template <class F>
void validated(TableReader& t, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    const std::string field = msg.substr(0, msg.find_first_of(" =:"));
    throw InputError(t.where(field.c_str()) + t.path() + "." + msg);
  }
}

}  // namespace

PlannerSpec readPlanner(TableReader& t, const PlannerSpec& base) {
  PlannerSpec s = base;
  planner::HapParams& p = s.params;
  if (t.string("name", s.name) && !planner::findPlanner(s.name))
    t.fail("name", "one of " + planner::plannerNames());
  readFields(t, planner::hapFields(), p);

  if (t.pushTable("budget")) {
    TableReader b(t.lua(), -1, t.childPath("budget"));
    readBudget(b, s.budget);
    lua_pop(t.L(), 1);
  }
  if (t.pushTable("follower")) {
    TableReader f(t.lua(), -1, t.childPath("follower"));
    readFields(f, planner::followerFields(), s.follower);
    f.finish();
    validated(f, [&] { s.follower.validate(); });
    lua_pop(t.L(), 1);
  }
  t.finish();
  validated(t, [&] { p.validate(); });
  // the planner's own switches (an ablation's) must leave valid parameters too
  validated(t, [&] { planner::effectiveParams(s.name, p).validate(); });
  return s;
}

}  // namespace hapsim::scenarios
