#include "scenarios/lua_state.h"

#include <lua.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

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

// registry key of the table of required modules: name -> value (false while it is loading)
constexpr const char* kModules = "hapsim.modules";

bool readText(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::stringstream text;
  text << f.rdbuf();
  out = text.str();
  return true;
}

bool isModuleName(const char* name) {
  const std::string s = name;
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// pushes "where: message" (the position of the Lua code that called the C function)
void pushError(lua_State* L, const std::string& message) {
  luaL_where(L, 1);
  lua_pushstring(L, message.c_str());
  lua_concat(L, 2);
}

// load(chunk, name, mode, env) with the mode forced to text; upvalue 1 is the base library's load
int loadTextOnly(lua_State* L) {
  if (lua_gettop(L) < 3) lua_settop(L, 3);
  lua_pushliteral(L, "t");
  lua_replace(L, 3);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// keep only the first line of a traceback: "file:line: message"
std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

// What Lua's messages call a chunk named "@path": the path itself, or "..." and its tail when the
// path is longer than Lua's LUA_IDSIZE (60 in Debian's build). Asked of Lua itself, so it holds
// whatever that size is.
std::string shortName(lua_State* L, const std::string& path) {
  if (luaL_loadbuffer(L, "", 0, ("@" + path).c_str()) != LUA_OK) {
    lua_pop(L, 1);
    return path;
  }
  lua_Debug ar;
  lua_getinfo(L, ">S", &ar);  // pops the function
  return ar.short_src;
}

// `msg` with every "short:" of a shortened name written as "path:"
std::string withFullName(lua_State* L, std::string msg, const std::string& path) {
  const std::string from = shortName(L, path) + ":";
  if (from == path + ":") return msg;
  const std::string to = path + ":";
  for (size_t at = msg.find(from); at != std::string::npos; at = msg.find(from, at + to.size()))
    msg.replace(at, from.size(), to);
  return msg;
}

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
  lua_getglobal(L_, "load");
  lua_pushcclosure(L_, loadTextOnly, 1);
  lua_setglobal(L_, "load");
  lua_newtable(L_);
  lua_setfield(L_, LUA_REGISTRYINDEX, kModules);
  lua_pushlightuserdata(L_, this);
  lua_pushcclosure(L_, &LuaState::require, 1);
  lua_setglobal(L_, "require");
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
  std::string text;
  if (!readText(path, text))
    throw InputError(path + ": cannot open file (expected a readable Lua script)");
  run(text, path, std::filesystem::path(path).parent_path().string());
}

void LuaState::runString(const std::string& code, const std::string& chunk_name,
                         const std::string& dir) {
  run(code, chunk_name, dir);
}

namespace {

// The body of require(name) with the name checked: leaves the module's value on the stack and
// returns true, or leaves an error message and returns false. No Lua error escapes it, so the
// C++ objects here are always destroyed (lua_error's longjmp would skip their destructors).
bool loadModule(lua_State* L, const char* name, const std::string& lib_dir,
                std::vector<LuaModule>& modules) {
  lua_getfield(L, LUA_REGISTRYINDEX, kModules);
  const int loaded = lua_gettop(L);
  lua_getfield(L, loaded, name);
  if (lua_toboolean(L, -1)) return true;  // loaded before: the cached value
  const bool loading = !lua_isnil(L, -1);
  lua_pop(L, 1);
  const std::string quoted = std::string("require(\"") + name + "\")";
  if (loading) {
    pushError(L, quoted + ": circular require (the module is still loading)");
    return false;
  }
  const std::string chunk =
      (std::filesystem::path(lib_dir) / (std::string(name) + ".lua")).string();
  std::string text;
  if (!readText(chunk, text)) {
    pushError(L,
              quoted + ": cannot open " + chunk + " (expected a module in lib/ beside the script)");
    return false;
  }
  modules.push_back({name, chunk, text});  // recorded first: its errors carry its name
  if (luaL_loadbufferx(L, text.data(), text.size(), ("@" + chunk).c_str(), "t") != LUA_OK) {
    const std::string msg =
        withFullName(L, lua_tostring(L, -1) ? lua_tostring(L, -1) : "cannot load", chunk);
    lua_pop(L, 1);
    lua_pushstring(L, (msg.rfind(chunk + ":", 0) == 0 ? msg : chunk + ": " + msg).c_str());
    return false;
  }
  lua_pushboolean(L, 0);  // mark it loading
  lua_setfield(L, loaded, name);
  if (lua_pcall(L, 0, 1, 0) != LUA_OK) {
    lua_pushnil(L);
    lua_setfield(L, loaded, name);
    return false;  // the message names the module's file and line
  }
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    lua_pushboolean(L, 1);  // a module that returns nothing is `true`, as in standard Lua
  }
  lua_pushvalue(L, -1);
  lua_setfield(L, loaded, name);
  return true;
}

}  // namespace

int LuaState::require(lua_State* L) {
  auto* self = static_cast<LuaState*>(lua_touserdata(L, lua_upvalueindex(1)));
  const char* name = luaL_checkstring(L, 1);
  if (!isModuleName(name)) {
    return luaL_error(L,
                      "require(\"%s\"): expected a module name of letters, digits and _ (it loads "
                      "lib/<name>.lua beside the script)",
                      name);
  }
  if (!loadModule(L, name, self->lib_dir_, self->modules_)) return lua_error(L);
  return 1;
}

std::string LuaState::withFullNames(std::string msg) const {
  msg = withFullName(L_, std::move(msg), chunk_name_);
  for (const LuaModule& m : modules_) msg = withFullName(L_, std::move(msg), m.chunk);
  return msg;
}

bool LuaState::hasPosition(const std::string& msg) const {
  if (msg.rfind(chunk_name_ + ":", 0) == 0) return true;
  return std::any_of(modules_.begin(), modules_.end(),
                     [&](const LuaModule& m) { return msg.rfind(m.chunk + ":", 0) == 0; });
}

void LuaState::run(const std::string& code, const std::string& chunk_name, const std::string& dir) {
  chunk_name_ = chunk_name;
  source_ = code;
  lib_dir_ = (std::filesystem::path(dir) / "lib").string();
  // "@name": Lua calls the chunk by its name, or by "..." and the name's tail when it is long;
  // withFullNames puts the whole name back
  if (luaL_loadbuffer(L_, code.data(), code.size(), ("@" + chunk_name).c_str()) != LUA_OK) {
    std::string msg = lua_tostring(L_, -1);
    lua_pop(L_, 1);
    throw InputError(withFullNames(firstLine(msg)));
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
    msg = withFullNames(firstLine(msg));
    // errors raised outside Lua code (the budget hook) carry no position: name the script
    if (!hasPosition(msg)) msg = chunk_name_ + ": " + msg;
    throw InputError(msg);
  }
}

}  // namespace hapsim::scenarios
