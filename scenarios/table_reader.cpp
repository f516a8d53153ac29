#include "scenarios/table_reader.h"

#include <lua.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <regex>
#include <sstream>

#include "engine/input_error.h"
#include "scenarios/lua_state.h"

namespace hapsim::scenarios {

namespace {

// 1-based line of the first `key =` (or `["key"] =`) in the text, 0 if none
int lineOf(const std::string& text, const std::string& key) {
  const bool identifier = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
  if (!identifier) return 0;
  const std::regex re("(^|[^A-Za-z0-9_])(" + key + "|\\[\\s*[\"']" + key +
                      "[\"']\\s*\\])\\s*=[^=]");
  // the first match that is not inside a comment
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    const auto pos = static_cast<size_t>(it->position(0));
    const size_t line_start =
        text.rfind('\n', pos) == std::string::npos ? 0 : text.rfind('\n', pos) + 1;
    if (text.substr(line_start, pos - line_start).find("--") != std::string::npos) continue;
    return 1 +
           static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  }
  return 0;
}

}  // namespace

TableReader::TableReader(const LuaState& lua, int index, std::string path)
    : lua_(&lua), L_(lua.L()), index_(lua_absindex(lua.L(), index)), path_(std::move(path)) {
  if (!lua_istable(L_, index_)) {
    throw InputError(lua.chunkName() + ": " + path_ + ": expected a table, got " +
                     luaL_typename(L_, index_));
  }
}

std::string TableReader::where(const char* key) const {
  int line = lineOf(lua_->sourceText(), key);
  if (line > 0) return lua_->chunkName() + ":" + std::to_string(line) + ": ";
  // a key the script took from a module it required
  for (const LuaModule& m : lua_->modules()) {
    line = lineOf(m.text, key);
    if (line > 0) return m.chunk + ":" + std::to_string(line) + ": ";
  }
  return lua_->chunkName() + ": ";
}

std::string TableReader::valueText(const char* key) const {
  lua_getfield(L_, index_, key);
  std::string s;
  if (lua_type(L_, -1) == LUA_TSTRING) {
    s = std::string("\"") + lua_tostring(L_, -1) + "\"";
  } else if (lua_type(L_, -1) == LUA_TNUMBER && std::isnan(lua_tonumber(L_, -1))) {
    s = "nan";  // not "-nan"
  } else if (lua_isnumber(L_, -1) || lua_isboolean(L_, -1) || lua_isnil(L_, -1)) {
    s = luaL_tolstring(L_, -1, nullptr);
    lua_pop(L_, 1);  // the string luaL_tolstring pushed
  } else {
    s = std::string("<") + luaL_typename(L_, -1) + ">";
  }
  lua_pop(L_, 1);
  return s;
}

void TableReader::fail(const char* key, const std::string& expected) const {
  throw InputError(where(key) + path_ + "." + key + " = " + valueText(key) + ": expected " +
                   expected);
}

bool TableReader::has(const char* key) const {
  lua_getfield(L_, index_, key);
  const bool present = !lua_isnil(L_, -1);
  lua_pop(L_, 1);
  return present;
}

int TableReader::type(const char* key) const {
  const int t = lua_getfield(L_, index_, key);
  lua_pop(L_, 1);
  return t;
}

void TableReader::accept(const char* key) { accepted_.emplace_back(key); }

void TableReader::push(const char* key) {
  accept(key);
  lua_getfield(L_, index_, key);
}

bool TableReader::number(const char* key, double& out, double lo, double hi, const char* unit) {
  accept(key);
  if (!has(key)) return false;
  lua_getfield(L_, index_, key);
  const bool ok = lua_type(L_, -1) == LUA_TNUMBER;
  const double v = ok ? lua_tonumber(L_, -1) : 0;
  lua_pop(L_, 1);
  if (!ok || !std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream e;
    e << "a number in [" << lo << ", " << hi << "]" << (*unit ? std::string(" ") + unit : "");
    fail(key, e.str());
  }
  out = v;
  return true;
}

bool TableReader::integer(const char* key, long long& out, long long lo, long long hi) {
  accept(key);
  if (!has(key)) return false;
  lua_getfield(L_, index_, key);
  int isint = 0;
  const lua_Integer v = lua_tointegerx(L_, -1, &isint);
  lua_pop(L_, 1);
  if (!isint || v < lo || v > hi)
    fail(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  out = v;
  return true;
}

bool TableReader::boolean(const char* key, bool& out) {
  accept(key);
  if (!has(key)) return false;
  lua_getfield(L_, index_, key);
  const bool ok = lua_isboolean(L_, -1);
  out = lua_toboolean(L_, -1);
  lua_pop(L_, 1);
  if (!ok) fail(key, "true or false");
  return true;
}

bool TableReader::string(const char* key, std::string& out) {
  accept(key);
  if (!has(key)) return false;
  lua_getfield(L_, index_, key);
  const bool ok = lua_type(L_, -1) == LUA_TSTRING;
  if (ok) out = lua_tostring(L_, -1);
  lua_pop(L_, 1);
  if (!ok) fail(key, "a string");
  return true;
}

bool TableReader::choice(const char* key, std::string& out,
                         std::initializer_list<const char*> choices) {
  std::string v;
  if (!string(key, v)) return false;
  std::string list;
  for (const char* c : choices) {
    if (v == c) {
      out = v;
      return true;
    }
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  fail(key, "one of " + list);
}

bool TableReader::pushTable(const char* key) {
  accept(key);
  if (!has(key)) return false;
  lua_getfield(L_, index_, key);
  if (!lua_istable(L_, -1)) {
    lua_pop(L_, 1);
    fail(key, "a table");
  }
  return true;
}

void TableReader::finish() const {
  lua_pushnil(L_);
  while (lua_next(L_, index_) != 0) {
    lua_pop(L_, 1);  // value
    std::string key;
    if (lua_type(L_, -1) == LUA_TSTRING)
      key = lua_tostring(L_, -1);
    else
      key = "[" + std::string(luaL_typename(L_, -1)) + " key]";
    if (std::find(accepted_.begin(), accepted_.end(), key) == accepted_.end()) {
      lua_pop(L_, 1);
      std::string list;
      for (const auto& a : std::set<std::string>(accepted_.begin(), accepted_.end()))
        list += (list.empty() ? "" : ", ") + a;
      throw InputError(where(key.c_str()) + "unknown key '" + path_ + "." + key +
                       "' (expected one of: " + list + ")");
    }
  }
}

void TableReader::popTable() const { lua_pop(L_, 1); }

}  // namespace hapsim::scenarios
