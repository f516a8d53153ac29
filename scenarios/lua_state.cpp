#include "scenarios/lua_state.h"

#include <lua.hpp>

#include <fstream>
#include <sstream>

#include "engine/input_error.h"

namespace hapsim::scenarios {

namespace {

// how often (in VM instructions) the budget hook runs
constexpr int kHookInterval = 10'000;

int traceback(lua_State* L) {
  const char* msg = lua_tostring(L, 1);
  luaL_traceback(L, L, msg ? msg : "(error object is not a string)", 1);
  return 1;
}

struct Budget {
  long left;
};

void budgetHook(lua_State* L, lua_Debug*) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  auto* b = static_cast<Budget*>(ud);
  b->left -= kHookInterval;
  if (b->left < 0) luaL_error(L, "instruction budget exhausted (endless loop?)");
}

// the allocator carries the budget as its user data (one place per state, no globals)
void* alloc(void*, void* ptr, size_t, size_t nsize) {
  if (nsize == 0) {
    free(ptr);
    return nullptr;
  }
  return realloc(ptr, nsize);
}

// keep only the first line of a traceback: "file:line: message"
std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

}  // namespace

LuaState::LuaState(uint64_t seed, long instruction_budget)
    : instruction_budget_(instruction_budget) {
  L_ = lua_newstate(alloc, new Budget{instruction_budget});
  if (!L_) throw std::runtime_error("lua: out of memory");
  luaL_requiref(L_, "_G", luaopen_base, 1);
  luaL_requiref(L_, LUA_TABLIBNAME, luaopen_table, 1);
  luaL_requiref(L_, LUA_STRLIBNAME, luaopen_string, 1);
  luaL_requiref(L_, LUA_MATHLIBNAME, luaopen_math, 1);
  lua_pop(L_, 4);
  for (const char* name : {"dofile", "loadfile"}) {
    lua_pushnil(L_);
    lua_setglobal(L_, name);
  }
  seedRandom(seed);
  lua_sethook(L_, budgetHook, LUA_MASKCOUNT, kHookInterval);
}

void LuaState::seedRandom(uint64_t seed) {
  // math.randomseed(seed): Lua 5.4's xoshiro256** is deterministic for a given seed
  lua_getglobal(L_, "math");
  lua_getfield(L_, -1, "randomseed");
  lua_pushinteger(L_, static_cast<lua_Integer>(seed));
  lua_call(L_, 1, 0);
  lua_pop(L_, 1);
}

LuaState::~LuaState() {
  void* ud = nullptr;
  lua_getallocf(L_, &ud);
  lua_close(L_);
  delete static_cast<Budget*>(ud);
}

void LuaState::runFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open file (expected a readable Lua script)");
  std::stringstream text;
  text << f.rdbuf();
  run(text.str(), path);
}

void LuaState::runString(const std::string& code, const std::string& chunk_name) {
  run(code, chunk_name);
}

void LuaState::run(const std::string& code, const std::string& chunk_name) {
  chunk_name_ = chunk_name;
  source_ = code;
  // "=name" makes Lua print the name as given in messages
  if (luaL_loadbuffer(L_, code.data(), code.size(), ("=" + chunk_name).c_str()) != LUA_OK) {
    std::string msg = lua_tostring(L_, -1);
    lua_pop(L_, 1);
    throw InputError(firstLine(msg));
  }
  call(0, 1);
}

void LuaState::call(int nargs, int results) {
  void* ud = nullptr;
  lua_getallocf(L_, &ud);
  static_cast<Budget*>(ud)->left = instruction_budget_;
  const int fn = lua_gettop(L_) - nargs;
  lua_pushcfunction(L_, traceback);
  lua_insert(L_, fn);
  const int rc = lua_pcall(L_, nargs, results, fn);
  lua_remove(L_, fn);
  if (rc != LUA_OK) {
    std::string msg = lua_tostring(L_, -1) ? lua_tostring(L_, -1) : "unknown Lua error";
    lua_pop(L_, 1);
    msg = firstLine(msg);
    // errors raised outside Lua code (the budget hook) carry no position: name the script
    if (msg.rfind(chunk_name_, 0) != 0) msg = chunk_name_ + ": " + msg;
    throw InputError(msg);
  }
}

}  // namespace hapsim::scenarios
