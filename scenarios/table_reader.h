#pragma once
// TableReader: reads a Lua table against a schema.
//
// Each accessor consumes one key, checks its type and range, and on a bad value throws
// InputError("file:line: path.key = value: expected ..."). finish() rejects every key that no
// accessor asked for ("unknown key", with "did you mean" or the accepted keys listed), so a typo
// never silently falls back to a default; a required key that is missing beside a near miss of it
// is reported as that typo. Values are read with metamethods, protected (LuaState::getField). Lines
// are found by looking for `key =` in the script's text, then in the modules it required.

#include <functional>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

struct lua_State;

namespace hapsim::scenarios {

class LuaState;

class TableReader {
 public:
  /// Reads the table at stack index `index` of `lua`; `path` names it in errors ("vehicle").
  TableReader(const LuaState& lua, int index, std::string path);

  /// Optional number in [lo, hi]; returns true and sets `out` when present.
  bool number(const char* key, double& out, double lo, double hi, const char* unit = "");
  /// Optional integer in [lo, hi].
  bool integer(const char* key, long long& out, long long lo, long long hi);
  bool boolean(const char* key, bool& out);
  bool string(const char* key, std::string& out);
  /// Optional string that must be one of `choices`.
  bool choice(const char* key, std::string& out, std::initializer_list<const char*> choices);
  /// Optional non-empty list of numbers, each finite, in [lo, hi] and, when `ascending`, above the
  /// one before; no holes, no named keys. Returns true and sets `out` when present.
  bool numberList(const char* key, std::vector<double>& out, double lo, double hi,
                  bool ascending = false, const char* unit = "");
  /// Optional list of strings (items 1 to #list); an item of another type fails with `expected`.
  /// Returns true and sets `out` when present.
  bool stringList(const char* key, std::vector<std::string>& out, const std::string& expected);
  /// If `key` is present it must be a table: calls f(i) for i = 1 to #list with item i pushed on
  /// the Lua stack (popped after), then pops the table; returns #list. -1 when absent.
  int forEachItem(const char* key, const std::function<void(int)>& f);
  /// True if the key is present (any type) — consumes nothing.
  bool has(const char* key) const;
  /// Lua type of the value (LUA_TNIL when absent) — consumes nothing.
  int type(const char* key) const;
  /// Marks a key as read (for keys handled by hand with push()).
  void accept(const char* key);
  /// Pushes the value of `key` on the Lua stack (nil when absent) and marks it read.
  void push(const char* key);
  /// If `key` is present it must be a table: pushes it, marks the key read and returns true.
  /// Read it with TableReader(lua(), -1, childPath(key)), then lua_pop it. False if absent.
  bool pushTable(const char* key);
  std::string childPath(const char* key) const { return path_ + "." + key; }
  /// Pops the table pushTable() pushed.
  void popTable() const;
  const LuaState& lua() const { return *lua_; }

  /// Throws for the first key no accessor asked for.
  void finish() const;

  /// "file:line: " for a key (line 0 omitted when not found).
  std::string where(const char* key) const;
  /// Throws InputError("file:line: path.key = value: expected what").
  [[noreturn]] void fail(const char* key, const std::string& expected) const;

  const std::string& path() const { return path_; }
  lua_State* L() const { return L_; }
  int index() const { return index_; }

 private:
  std::string valueText(const char* key) const;
  /// A key of the table itself, not yet accepted, that is a near miss of `word` ("" if none).
  std::string ownKeyNear(const std::string& word) const;

  const LuaState* lua_ = nullptr;
  lua_State* L_ = nullptr;
  int index_ = 0;
  std::string path_;
  std::vector<std::string> accepted_;
};

/// Calls f(reader) on the table at `key` when present (checking its keys with finish()), then
/// pops it. False if absent.
template <class F>
bool withTable(TableReader& t, const char* key, F&& f) {
  if (!t.pushTable(key)) return false;
  TableReader child(t.lua(), -1, t.childPath(key));
  f(child);
  child.finish();
  t.popTable();
  return true;
}

}  // namespace hapsim::scenarios
