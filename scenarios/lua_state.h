#pragma once
// LuaState: a sandboxed Lua 5.4 state for scenario and definition scripts.
//
// Only the base, table, string and math libraries are open (no io, os, package, debug); dofile
// and loadfile are removed, scripts and `load` take text only (a binary chunk can crash the VM),
// and setmetatable refuses __gc (a finalizer would run after the run, where nothing bounds it).
// `require(name)` loads `lib/<name>.lua` beside the top-level script, and nothing else: the name
// is letters, digits and `_`, the file is text, each module runs once per state (later calls
// return its cached value) under the same limits. math.random is seeded from the run's seed.
//
// Every call runs under lua_pcall with a traceback and three limits (LuaLimits): an instruction
// budget for endless Lua loops, a memory cap in the allocator, and a CPU-time limit a watchdog
// thread enforces for what the budget cannot see (a backtracking string pattern runs in C). The
// first two become InputError("file:line: message"); the third cannot unwind C code, so it ends
// the process with exit code 2 through fatalInputError (fatal_exit.h).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

struct lua_State;

namespace hapsim::scenarios {

/// The string at `index` whole (NUL bytes included; std::string(lua_tostring) would stop at one).
std::string luaString(lua_State* L, int index);

/// The Lua release scripts run on ("Lua 5.4.6"), for a run's provenance.
std::string luaRelease();

/// What one call into Lua may use. Defaults come from the environment (fromEnvironment).
struct LuaLimits {
  long instructions = 200'000'000;   ///< Lua VM instructions per call
  double cpu_seconds = 10;           ///< CPU time per call, C code included
  size_t memory_bytes = 256u << 20;  ///< everything the state holds

  /// The defaults, with HAPSIM_LUA_MEMORY_MB and HAPSIM_LUA_CPU_S applied when set; throws
  /// InputError naming the variable for a value that is not a positive number.
  static LuaLimits fromEnvironment();
};

/// A module a script required: `require("name")` read `chunk` (the path as opened).
struct LuaModule {
  std::string name;   // "validation"
  std::string chunk;  // "scenarios/lib/validation.lua"
  std::string text;
};

class LuaState {
 public:
  /// `seed` seeds math.random; `limits` bound each call.
  explicit LuaState(uint64_t seed = 0, LuaLimits limits = LuaLimits::fromEnvironment());
  ~LuaState();
  LuaState(const LuaState&) = delete;
  LuaState& operator=(const LuaState&) = delete;

  /// Runs a script file and leaves its single return value on the stack. Throws InputError for a
  /// missing file, one that is not a regular file or is over 16 MB, a precompiled chunk, a syntax
  /// error or a runtime error ("file:line: message"). A UTF-8 BOM and a `#!` first line are
  /// skipped, as the standard `lua` does.
  void runFile(const std::string& path);
  /// Same for a string; `chunk_name` is what errors call it (e.g. "demo.lua"); `require` looks
  /// in `dir`/lib.
  void runString(const std::string& code, const std::string& chunk_name,
                 const std::string& dir = "");

  /// Calls the function at stack index `fn_index` (args already pushed after it) under pcall with
  /// a traceback; leaves `results` values. Throws InputError with the traceback's first line.
  void call(int nargs, int results);

  /// Pushes t[key] of the table at `index`, metamethods included, under the call's limits.
  /// Throws InputError("file:line: message") when a metamethod fails. Returns the value's type.
  int getField(int index, const char* key) const;
  /// t[key] = the value at the top of the stack (popped), __newindex included, protected.
  void setField(int index, const char* key) const;

  /// Reseeds math.random (deterministic for a seed).
  void seedRandom(uint64_t seed);

  lua_State* L() const { return L_; }
  /// The allocator's accounting, the call's budget and its watchdog (lua_state.cpp).
  struct Guard;
  /// The chunk name of the last script run (for error messages).
  const std::string& chunkName() const { return chunk_name_; }
  /// The text of the last script run (for finding the line of a key).
  const std::string& sourceText() const { return source_; }
  /// The modules the scripts required so far, in the order they were first loaded.
  const std::vector<LuaModule>& modules() const { return modules_; }
  /// True if `msg` starts with "chunk:" for the script or one of its modules.
  bool hasPosition(const std::string& msg) const;

 private:
  void run(std::string code, const std::string& chunk_name, const std::string& dir);
  /// lua_pcall under the limits; on an error returns its one-line message (else empty).
  std::string protectedCall(int nargs, int results) const;
  /// `msg` with the script's and the modules' names in full where Lua shortened them.
  std::string withFullNames(std::string msg) const;
  static int require(lua_State* L);

  Guard* guard_ = nullptr;
  lua_State* L_ = nullptr;
  std::string chunk_name_, source_, lib_dir_;
  std::vector<LuaModule> modules_;
};

}  // namespace hapsim::scenarios
