#include "scenarios/lua_state.h"

#include <lua.hpp>

#include <pthread.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "core/input_error.h"
#include "scenarios/fatal_exit.h"

namespace hapsim::scenarios {

// The limits of one state: the allocator's accounting, the instruction budget of the current
// call, and the watchdog that ends the process when a call runs past its CPU time.
struct LuaState::Guard {
  LuaLimits limits;
  std::string chunk;  // the script, for the watchdog's message
  // allocator (runs on the thread that calls into Lua)
  size_t used = 0;
  bool capped = false;   // the cap holds inside calls only: outside one a failed
  bool hit_cap = false;  // allocation would be an unprotected error (a panic)
  long budget_left = 0;
  int depth = 0;  // nested protected calls (a metamethod read inside a callback)
  // watchdog
  std::mutex mutex;
  std::condition_variable wake;
  std::thread thread;
  bool stop = false, armed = false;
  clockid_t clock{};
  double cpu_at_start = 0;

  void watch();
  void arm();
  void disarm();
};

namespace {

// how often (in VM instructions) the budget hook runs
constexpr int kHookInterval = 10'000;
// how often the watchdog looks at a call's CPU time
constexpr auto kWatchdogPeriod = std::chrono::milliseconds(50);
// scripts and modules larger than this are refused before they are read whole
constexpr std::uintmax_t kMaxScriptBytes = 16u << 20;

double cpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// the message handler: the error with a traceback; a non-string error object (error({}))
// gets the position of the Lua code that raised it
int traceback(lua_State* L) {
  // Lua strings only: an error here unwinds with longjmp, past any C++ object
  if (lua_type(L, 1) == LUA_TSTRING || lua_type(L, 1) == LUA_TNUMBER) {
    luaL_traceback(L, L, lua_tostring(L, 1), 1);
    return 1;
  }
  lua_pushliteral(L, "");
  lua_Debug ar;
  for (int level = 1; lua_getstack(L, level, &ar); ++level) {
    lua_getinfo(L, "Sl", &ar);
    if (ar.currentline > 0) {
      lua_pop(L, 1);
      lua_pushfstring(L, "%s:%d: ", ar.short_src, ar.currentline);
      break;
    }
  }
  lua_pushfstring(L, "%serror object is a %s value (expected a string message)",
                  lua_tostring(L, -1), luaL_typename(L, 1));
  luaL_traceback(L, L, lua_tostring(L, -1), 1);
  return 1;
}

LuaState::Guard& guardOf(lua_State* L) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  return *static_cast<LuaState::Guard*>(ud);
}

void budgetHook(lua_State* L, lua_Debug*) {
  LuaState::Guard& g = guardOf(L);
  g.budget_left -= kHookInterval;
  if (g.budget_left < 0) luaL_error(L, "instruction budget exhausted (endless loop?)");
}

// the allocator: realloc with the state's memory counted and capped. `osize` is the old block's
// size only when `ptr` is set (else it tells the object's type).
void* alloc(void* ud, void* ptr, size_t osize, size_t nsize) {
  auto* g = static_cast<LuaState::Guard*>(ud);
  const size_t old = ptr ? osize : 0;
  if (nsize == 0) {
    free(ptr);
    g->used -= old;
    return nullptr;
  }
  if (g->capped && nsize > old && g->used - old + nsize > g->limits.memory_bytes) {
    g->hit_cap = true;  // Lua collects garbage and tries once more before it raises the error
    return nullptr;
  }
  void* p = realloc(ptr, nsize);
  if (p) g->used = g->used - old + nsize;
  return p;
}

// an unprotected error (only an allocation that fails outside a call, the cap being off there)
int panic(lua_State* L) {
  const char* msg = lua_tostring(L, -1);
  std::fprintf(stderr, "hapsim: internal error: Lua: %s\n", msg ? msg : "unprotected error");
  std::fflush(stderr);
  _exit(3);
}

}  // namespace

void LuaState::Guard::watch() {
  std::unique_lock<std::mutex> lock(mutex);
  while (!stop) {
    wake.wait_for(lock, kWatchdogPeriod);
    if (armed && cpuSeconds(clock) - cpu_at_start > limits.cpu_seconds) {
      std::ostringstream os;
      os << chunk << ": a call into the script ran past its CPU-time limit of "
         << limits.cpu_seconds
         << " s (a string pattern that backtracks without end? HAPSIM_LUA_CPU_S sets the limit)";
      fatalInputError(os.str());
    }
  }
}

void LuaState::Guard::arm() {
  std::lock_guard<std::mutex> lock(mutex);
  if (!thread.joinable()) thread = std::thread([this] { watch(); });
  pthread_getcpuclockid(pthread_self(), &clock);
  cpu_at_start = cpuSeconds(clock);
  armed = true;
}

void LuaState::Guard::disarm() {
  std::lock_guard<std::mutex> lock(mutex);
  armed = false;
}

std::string luaRelease() { return LUA_RELEASE; }

std::string luaString(lua_State* L, int index) {
  size_t n = 0;
  const char* s = lua_tolstring(L, index, &n);
  return s ? std::string(s, n) : std::string();
}

LuaLimits LuaLimits::fromEnvironment() {
  LuaLimits l;
  auto read = [](const char* name, double& out) {
    const char* text = std::getenv(name);
    if (!text) return false;
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (!*text || *end || !std::isfinite(v) || !(v > 0) || v > 1e6)
      throw InputError(std::string(name) + "=" + text +
                       ": expected a positive number (at most 1e6)");
    out = v;
    return true;
  };
  double v = 0;
  if (read("HAPSIM_LUA_MEMORY_MB", v)) l.memory_bytes = static_cast<size_t>(v * (1 << 20));
  if (read("HAPSIM_LUA_CPU_S", v)) l.cpu_seconds = v;
  return l;
}

namespace {

// registry key of the table of required modules: name -> value (false while it is loading)
constexpr const char* kModules = "hapsim.modules";

// Reads a script: "" when it is read, else why not (a FIFO or /dev/zero is never read)
std::string readText(const std::string& path, std::string& out) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return "cannot open";
  if (!std::filesystem::is_regular_file(status)) return "not a regular file";
  if (std::filesystem::file_size(path, ec) > kMaxScriptBytes)
    return "larger than " + std::to_string(kMaxScriptBytes >> 20) + " MB";
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot open";
  std::stringstream text;
  text << f.rdbuf();
  out = text.str();
  return "";
}

// Script text as Lua takes it: a UTF-8 BOM dropped and a `#` first line (#!) blanked, as the
// standard interpreter does, so line numbers stay those of the file. A precompiled chunk is
// refused: crafted bytecode can crash the VM.
std::string sourceForLua(std::string text, const std::string& chunk) {
  if (text.rfind(LUA_SIGNATURE, 0) == 0)
    throw InputError(chunk + ": precompiled chunks are not accepted (expected Lua source text)");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  if (!text.empty() && text[0] == '#') text.erase(0, text.find('\n'));
  return text;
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

// setmetatable(t, mt) refusing a metatable with __gc; upvalue 1 is the base library's
int setMetatableWithoutGc(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    const bool gc = lua_rawget(L, 2) != LUA_TNIL;
    lua_pop(L, 1);
    if (gc)
      return luaL_error(L,
                        "setmetatable: __gc finalizers are not allowed in scenario scripts (they "
                        "would run after the run has ended)");
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

int getTable(lua_State* L) {  // (t, key) -> t[key]
  lua_gettable(L, 1);
  return 1;
}

int setTable(lua_State* L) {  // (t, key, value): t[key] = value
  lua_settable(L, 1);
  return 0;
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

LuaState::LuaState(uint64_t seed, LuaLimits limits) : guard_(new Guard) {
  guard_->limits = limits;
  L_ = lua_newstate(alloc, guard_);
  if (!L_) {
    delete guard_;
    throw std::runtime_error("lua: out of memory");
  }
  lua_atpanic(L_, panic);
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
  lua_getglobal(L_, "setmetatable");
  lua_pushcclosure(L_, setMetatableWithoutGc, 1);
  lua_setglobal(L_, "setmetatable");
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
  lua_close(L_);  // no script code runs here: setmetatable refused every finalizer
  {
    std::lock_guard<std::mutex> lock(guard_->mutex);
    guard_->stop = true;
  }
  guard_->wake.notify_one();
  if (guard_->thread.joinable()) guard_->thread.join();
  delete guard_;
}

void LuaState::runFile(const std::string& path) {
  std::string text;
  if (const std::string why = readText(path, text); !why.empty())
    throw InputError(path + ": " + (why == "cannot open" ? "cannot open file" : why) +
                     " (expected a readable Lua script)");
  run(std::move(text), path, std::filesystem::path(path).parent_path().string());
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
  if (const std::string why = readText(chunk, text); !why.empty()) {
    pushError(L, quoted + ": cannot open " + chunk + (why == "cannot open" ? "" : ": " + why) +
                     " (expected a module in lib/ beside the script)");
    return false;
  }
  modules.push_back({name, chunk, text});  // recorded first: its errors carry its name
  std::string code;
  try {
    code = sourceForLua(text, chunk);
  } catch (const InputError& e) {
    lua_pushstring(L, e.what());
    return false;
  }
  if (luaL_loadbufferx(L, code.data(), code.size(), ("@" + chunk).c_str(), "t") != LUA_OK) {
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

void LuaState::run(std::string code, const std::string& chunk_name, const std::string& dir) {
  chunk_name_ = chunk_name;
  guard_->chunk = chunk_name;
  source_ = code;
  lib_dir_ = (std::filesystem::path(dir) / "lib").string();
  code = sourceForLua(std::move(code), chunk_name);
  // "@name": Lua calls the chunk by its name, or by "..." and the name's tail when it is long;
  // withFullNames puts the whole name back
  if (luaL_loadbufferx(L_, code.data(), code.size(), ("@" + chunk_name).c_str(), "t") != LUA_OK) {
    std::string msg = lua_tostring(L_, -1);
    lua_pop(L_, 1);
    throw InputError(withFullNames(firstLine(msg)));
  }
  call(0, 1);
}

std::string LuaState::protectedCall(int nargs, int results) const {
  Guard& g = *guard_;
  const bool outer = g.depth++ == 0;
  if (outer) {
    g.budget_left = g.limits.instructions;
    g.hit_cap = false;
    g.capped = true;
    g.arm();
  }
  const int fn = lua_gettop(L_) - nargs;
  lua_pushcfunction(L_, traceback);
  lua_insert(L_, fn);
  const int rc = lua_pcall(L_, nargs, results, fn);
  lua_remove(L_, fn);
  if (outer) {
    g.disarm();
    g.capped = false;
  }
  --g.depth;
  if (rc == LUA_OK) return "";
  std::string msg = lua_tostring(L_, -1) ? lua_tostring(L_, -1) : "unknown Lua error";
  lua_pop(L_, 1);
  if (rc == LUA_ERRMEM && g.hit_cap) {
    std::ostringstream os;
    os << "memory limit of " << (g.limits.memory_bytes >> 20)
       << " MB exceeded (a script may hold at most that; HAPSIM_LUA_MEMORY_MB sets the limit)";
    msg = os.str();
  }
  msg = withFullNames(firstLine(msg));
  // errors raised outside Lua code (the budget hook, the allocator) carry no position
  if (!hasPosition(msg)) msg = chunk_name_ + ": " + msg;
  return msg;
}

void LuaState::call(int nargs, int results) {
  const std::string error = protectedCall(nargs, results);
  if (!error.empty()) throw InputError(error);
}

int LuaState::getField(int index, const char* key) const {
  index = lua_absindex(L_, index);
  lua_pushcfunction(L_, getTable);
  lua_pushvalue(L_, index);
  lua_pushstring(L_, key);
  if (const std::string error = protectedCall(2, 1); !error.empty()) throw InputError(error);
  return lua_type(L_, -1);
}

void LuaState::setField(int index, const char* key) const {
  index = lua_absindex(L_, index);
  lua_pushcfunction(L_, setTable);
  lua_pushvalue(L_, index);
  lua_pushstring(L_, key);
  lua_rotate(L_, -4, -1);  // the value above the key: setTable(t, key, value)
  if (const std::string error = protectedCall(3, 0); !error.empty()) throw InputError(error);
}

}  // namespace hapsim::scenarios
