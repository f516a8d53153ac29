#pragma once
// LuaState: a sandboxed Lua 5.4 state for scenario and definition scripts.
//
// Only the base, table, string and math libraries are open (no io, os, package, debug); dofile
// and loadfile are removed and `load` takes text only (a binary chunk can crash the VM).
// `require(name)` loads `lib/<name>.lua` beside the top-level script, and nothing else: the name
// is letters, digits and `_`, the file is text, each module runs once per state (later calls
// return its cached value) under the same instruction budget. math.random is seeded from the
// run's seed. Every call runs under lua_pcall with a traceback, and an instruction budget turns
// an endless loop into an error. Errors become InputError("file:line: message").

#include <cstdint>
#include <string>
#include <vector>

struct lua_State;

namespace hapsim::scenarios {

/// A module a script required: `require("name")` read `chunk` (the path as opened).
struct LuaModule {
  std::string name;   // "validation"
  std::string chunk;  // "scenarios/lib/validation.lua"
  std::string text;
};

class LuaState {
 public:
  /// `seed` seeds math.random; `instruction_budget` bounds any one call (Lua VM instructions).
  explicit LuaState(uint64_t seed = 0, long instruction_budget = 200'000'000);
  ~LuaState();
  LuaState(const LuaState&) = delete;
  LuaState& operator=(const LuaState&) = delete;

  /// Runs a script file and leaves its single return value on the stack. Throws InputError for a
  /// missing file, a syntax error or a runtime error ("file:line: message").
  void runFile(const std::string& path);
  /// Same for a string; `chunk_name` is what errors call it (e.g. "demo.lua"); `require` looks
  /// in `dir`/lib.
  void runString(const std::string& code, const std::string& chunk_name,
                 const std::string& dir = "");

  /// Calls the function at stack index `fn_index` (args already pushed after it) under pcall with
  /// a traceback; leaves `results` values. Throws InputError with the traceback's first line.
  void call(int nargs, int results);

  /// Reseeds math.random (deterministic for a seed).
  void seedRandom(uint64_t seed);

  lua_State* L() const { return L_; }
  /// The chunk name of the last script run (for error messages).
  const std::string& chunkName() const { return chunk_name_; }
  /// The text of the last script run (for finding the line of a key).
  const std::string& sourceText() const { return source_; }
  /// The modules the scripts required so far, in the order they were first loaded.
  const std::vector<LuaModule>& modules() const { return modules_; }
  /// True if `msg` starts with "chunk:" for the script or one of its modules.
  bool hasPosition(const std::string& msg) const;

 private:
  void run(const std::string& code, const std::string& chunk_name, const std::string& dir);
  /// `msg` with the script's and the modules' names in full where Lua shortened them.
  std::string withFullNames(std::string msg) const;
  static int require(lua_State* L);

  lua_State* L_ = nullptr;
  long instruction_budget_;
  std::string chunk_name_, source_, lib_dir_;
  std::vector<LuaModule> modules_;
};

}  // namespace hapsim::scenarios
