#include "scenarios/lua_sim_api.h"

#include <lua.hpp>

#include "engine/text.h"
#include "engine/vehicle_sim.h"
#include "planner/hap.h"

namespace hapsim::scenarios {

namespace {

// registry key of the box (a userdata holding the SimControl*) every sim function shares
constexpr const char* kSimBox = "hapsim.sim";

SimControl& control(lua_State* L) {
  auto* const* box = static_cast<SimControl**>(lua_touserdata(L, lua_upvalueindex(1)));
  if (!*box) luaL_error(L, "sim: the run has ended (sim is valid only inside the run's callbacks)");
  return **box;
}

// A string argument whole, refused when it is not UTF-8 (result.json is UTF-8). No C++ object
// lives across a Lua error here: it unwinds with longjmp.
std::string utf8Arg(lua_State* L, int arg) {
  size_t n = 0;
  const char* s = luaL_checklstring(L, arg, &n);
  if (!engine::isValidUtf8(std::string(s, n)))
    luaL_argerror(L, arg, "expected text in valid UTF-8");
  return std::string(s, n);
}

void setNumber(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}

int simTime(lua_State* L) {
  lua_pushnumber(L, control(L).sim->time());
  return 1;
}

int simPose(lua_State* L) {
  const engine::VehicleSample& s = control(L).sim->monitor().last();
  lua_createtable(L, 0, 6);
  setNumber(L, "x", s.position.x());
  setNumber(L, "y", s.position.y());
  setNumber(L, "z", s.position.z());
  setNumber(L, "roll", s.roll);
  setNumber(L, "pitch", s.pitch);
  setNumber(L, "yaw", s.yaw);
  return 1;
}

int simSpeed(lua_State* L) {
  lua_pushnumber(L, control(L).sim->monitor().last().v);
  return 1;
}

int simGoal(lua_State* L) {
  const SimControl& c = control(L);
  lua_createtable(L, 0, 2);
  setNumber(L, "x", c.goal.x());
  setNumber(L, "y", c.goal.y());
  return 1;
}

int simMapStats(lua_State* L) {
  const SimControl& c = control(L);
  lua_createtable(L, 0, 2);
  setNumber(L, "known_cells", c.known_cells);
  setNumber(L, "explored_fraction", c.explored_fraction);
  return 1;
}

int simPlannerStats(lua_State* L) {
  const planner::PlanStats& s = control(L).planner_stats;
  lua_createtable(L, 0, 5);
  setNumber(L, "tree_nodes", static_cast<double>(s.tree_nodes));
  setNumber(L, "graph_vertices", static_cast<double>(s.graph_vertices));
  setNumber(L, "graph_edges", static_cast<double>(s.graph_edges));
  setNumber(L, "hazards", static_cast<double>(s.hazards));
  setNumber(L, "bytes", static_cast<double>(s.bytes));
  return 1;
}

int simSetGoal(lua_State* L) {
  SimControl& c = control(L);
  c.goal = {luaL_checknumber(L, 1), luaL_checknumber(L, 2)};
  c.goal_changed = true;
  return 0;
}

int simPush(lua_State* L) {
  const btVector3 j(static_cast<btScalar>(luaL_checknumber(L, 1)),
                    static_cast<btScalar>(luaL_checknumber(L, 2)),
                    static_cast<btScalar>(luaL_optnumber(L, 3, 0.0)));
  // applied `dz` m above the chassis centre of mass (world z): a lateral push up high rolls it
  const btVector3 at(0, 0, static_cast<btScalar>(luaL_optnumber(L, 4, 0.0)));
  control(L).sim->vehicle().chassis()->applyImpulse(j, at);
  return 0;
}

int simLog(lua_State* L) {
  SimControl& c = control(L);
  const int type = lua_type(L, 2);
  if (type != LUA_TNUMBER && type != LUA_TBOOLEAN && type != LUA_TSTRING)
    return luaL_argerror(L, 2, "expected a number, string or boolean");
  if (type == LUA_TSTRING) utf8Arg(L, 2);  // checked before any C++ object is made
  const std::string key = utf8Arg(L, 1);
  if (type == LUA_TNUMBER)
    c.log[key] = lua_tonumber(L, 2);
  else if (type == LUA_TBOOLEAN)
    c.log[key] = static_cast<bool>(lua_toboolean(L, 2));
  else
    c.log[key] = utf8Arg(L, 2);
  return 0;
}

int simStop(lua_State* L) {
  // static: luaL_argerror does not return, and may not run a destructor on its way out
  static const std::string kExpected = "expected one of " + outcomeNames(true);
  Outcome outcome{};
  if (!parse(luaL_checkstring(L, 1), outcome) || !isRunOutcome(outcome))
    return luaL_argerror(L, 1, kExpected.c_str());
  control(L).stop_outcome = outcome;
  return 0;
}

}  // namespace

void pushSimTable(lua_State* L, SimControl* c) {
  static const luaL_Reg kFunctions[] = {
      {"time", simTime},        {"pose", simPose},          {"speed", simSpeed},
      {"goal", simGoal},        {"map_stats", simMapStats}, {"planner_stats", simPlannerStats},
      {"set_goal", simSetGoal}, {"push", simPush},          {"log", simLog},
      {"stop", simStop},        {nullptr, nullptr},
  };
  if (lua_getfield(L, LUA_REGISTRYINDEX, kSimBox) != LUA_TUSERDATA) {
    lua_pop(L, 1);
    lua_newuserdatauv(L, sizeof(SimControl*), 0);
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, kSimBox);
  }
  *static_cast<SimControl**>(lua_touserdata(L, -1)) = c;
  luaL_newlibtable(L, kFunctions);
  lua_insert(L, -2);
  luaL_setfuncs(L, kFunctions, 1);
}

void releaseSimTables(lua_State* L) {
  if (lua_getfield(L, LUA_REGISTRYINDEX, kSimBox) == LUA_TUSERDATA)
    *static_cast<SimControl**>(lua_touserdata(L, -1)) = nullptr;
  lua_pop(L, 1);
}

}  // namespace hapsim::scenarios
