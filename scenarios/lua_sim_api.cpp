#include "scenarios/lua_sim_api.h"

#include <lua.hpp>

#include "engine/vehicle_sim.h"
#include "planner/hap.h"

namespace hapsim::scenarios {

namespace {

SimControl& control(lua_State* L) {
  return *static_cast<SimControl*>(lua_touserdata(L, lua_upvalueindex(1)));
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
  const char* key = luaL_checkstring(L, 1);
  switch (lua_type(L, 2)) {
    case LUA_TNUMBER:
      c.log[key] = lua_tonumber(L, 2);
      break;
    case LUA_TBOOLEAN:
      c.log[key] = static_cast<bool>(lua_toboolean(L, 2));
      break;
    case LUA_TSTRING:
      c.log[key] = lua_tostring(L, 2);
      break;
    default:
      return luaL_argerror(L, 2, "expected a number, string or boolean");
  }
  return 0;
}

int simStop(lua_State* L) {
  const std::string outcome = luaL_checkstring(L, 1);
  if (!isOutcomeName(outcome))
    return luaL_argerror(
        L, 1, "expected reached, tipped, stuck, fell_off, timeout, unreachable or physics_error");
  control(L).stop_outcome = outcome;
  return 0;
}

}  // namespace

bool isOutcomeName(const std::string& n) {
  for (const char* o :
       {"reached", "tipped", "stuck", "fell_off", "timeout", "unreachable", "physics_error"})
    if (n == o) return true;
  return false;
}

void pushSimTable(lua_State* L, SimControl* c) {
  static const luaL_Reg kFunctions[] = {
      {"time", simTime},        {"pose", simPose},          {"speed", simSpeed},
      {"goal", simGoal},        {"map_stats", simMapStats}, {"planner_stats", simPlannerStats},
      {"set_goal", simSetGoal}, {"push", simPush},          {"log", simLog},
      {"stop", simStop},        {nullptr, nullptr},
  };
  luaL_newlibtable(L, kFunctions);
  lua_pushlightuserdata(L, c);
  luaL_setfuncs(L, kFunctions, 1);
}

}  // namespace hapsim::scenarios
