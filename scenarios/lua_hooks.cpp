#include "scenarios/lua_hooks.h"

#include <lua.hpp>

#include "scenarios/lua_sim_api.h"

namespace hapsim::scenarios {

namespace {

void pushValue(lua_State* L, const RunEvent::Value& v) {
  if (const auto* s = std::get_if<std::string>(&v))
    lua_pushlstring(L, s->data(), s->size());
  else if (const auto* i = std::get_if<int>(&v))
    lua_pushnumber(L, static_cast<double>(*i));
  else
    lua_pushnumber(L, std::get<double>(v));
}

}  // namespace

void LuaHooks::start(SimControl& sim) {
  if (on_start_ >= 0) call(on_start_, sim, 0);
}

void LuaHooks::tick(SimControl& sim, double t) {
  if (on_tick_ < 0) return;
  lua_pushnumber(lua_.L(), t);
  call(on_tick_, sim, 1);
}

void LuaHooks::event(SimControl& sim, const RunEvent& e) {
  if (on_event_ < 0) return;
  lua_State* L = lua_.L();
  lua_newtable(L);
  lua_pushnumber(L, e.t);
  lua_setfield(L, -2, "t");
  lua_pushlstring(L, e.type.data(), e.type.size());
  lua_setfield(L, -2, "type");
  for (const auto& [key, value] : e.fields) {
    pushValue(L, value);
    lua_setfield(L, -2, key.c_str());
  }
  call(on_event_, sim, 1);
}

void LuaHooks::ended() { releaseSimTables(lua_.L()); }

void LuaHooks::call(int ref, SimControl& sim, int extra_args) {
  lua_State* L = lua_.L();
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
  pushSimTable(L, &sim);
  // move function and sim below the extra arguments
  lua_rotate(L, -(extra_args + 2), 2);
  lua_.call(1 + extra_args, 0);
}

}  // namespace hapsim::scenarios
