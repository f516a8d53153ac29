#include "scenarios/table_reader.h"

#include <lua.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/input_error.h"
#include "engine/text.h"
#include "scenarios/lua_state.h"

namespace hapsim::scenarios {

namespace {

bool isIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// true when `text` at `pos` is `=` (after blanks) and not `==`
bool assignmentAt(const std::string& text, size_t pos) {
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
  return pos < text.size() && text[pos] == '=' && (pos + 1 == text.size() || text[pos + 1] != '=');
}

// true when `key =` or `["key"] =` starts at `pos`
bool keyAssignedAt(const std::string& text, size_t pos, const std::string& key) {
  if (pos > 0 && isIdentChar(text[pos - 1])) return false;
  if (text.compare(pos, key.size(), key) == 0 && !isIdentChar(text[pos + key.size()]))
    return assignmentAt(text, pos + key.size());
  if (text[pos] != '[') return false;
  size_t i = pos + 1;
  while (i < text.size() && text[i] == ' ') ++i;
  if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return false;
  const char quote = text[i++];
  if (text.compare(i, key.size(), key) != 0 || text[i + key.size()] != quote) return false;
  i += key.size() + 1;
  while (i < text.size() && text[i] == ' ') ++i;
  return i < text.size() && text[i] == ']' && assignmentAt(text, i + 1);
}

// 1-based line of the first `key =` (or `["key"] =`) outside a comment, 0 if none. A plain scan:
// the key is user text, and a pattern built from it can be arbitrarily long.
int lineOf(const std::string& text, const std::string& key) {
  if (key.empty() || !std::all_of(key.begin(), key.end(), isIdentChar)) return 0;
  int line = 1;
  bool comment = false;  // after "--" on this line
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
    } else if (!comment && c == '-' && i + 1 < text.size() && text[i + 1] == '-') {
      comment = true;
    } else if (!comment && (c == key[0] || c == '[') && keyAssignedAt(text, i, key)) {
      return line;
    }
  }
  return 0;
}

// a key as messages show it: long ones cut, so the message stays one readable line
std::string shownKey(const std::string& key) {
  constexpr size_t kMax = 64;
  if (key.size() <= kMax) return key;
  return key.substr(0, kMax) + "... (" + std::to_string(key.size()) + " characters)";
}

// Levenshtein distance, for "did you mean"
size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// a typo of `word`: at most one edit for short words, two for longer ones
bool isNear(const std::string& typed, const std::string& word) {
  if (typed.size() > word.size() + 2 || word.size() > typed.size() + 2) return false;
  return editDistance(typed, word) <= (word.size() <= 4 ? 1u : 2u);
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
  lua_->getField(index_, key);
  std::string s;
  if (lua_type(L_, -1) == LUA_TSTRING) {
    s.append("\"").append(shownKey(engine::printable(luaString(L_, -1)))).append("\"");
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
  // a required key left out is often a typo of it: name the typo, where it is
  if (!has(key)) {
    const std::string typo = ownKeyNear(key);
    if (!typo.empty())
      throw InputError(where(typo.c_str()) + "unknown key '" + path_ + "." + shownKey(typo) +
                       "' (did you mean '" + key + "'?)");
  }
  throw InputError(where(key) + path_ + "." + key + " = " + valueText(key) + ": expected " +
                   expected);
}

std::string TableReader::ownKeyNear(const std::string& word) const {
  std::string found;
  lua_pushnil(L_);
  while (lua_next(L_, index_) != 0) {
    lua_pop(L_, 1);  // value
    if (lua_type(L_, -1) == LUA_TSTRING && found.empty()) {
      const std::string k = luaString(L_, -1);
      if (k != word && isNear(k, word) &&
          std::find(accepted_.begin(), accepted_.end(), k) == accepted_.end())
        found = k;
    }
  }
  return found;
}

bool TableReader::has(const char* key) const {
  lua_->getField(index_, key);
  const bool present = !lua_isnil(L_, -1);
  lua_pop(L_, 1);
  return present;
}

int TableReader::type(const char* key) const {
  const int t = lua_->getField(index_, key);
  lua_pop(L_, 1);
  return t;
}

void TableReader::accept(const char* key) { accepted_.emplace_back(key); }

void TableReader::push(const char* key) {
  accept(key);
  lua_->getField(index_, key);
}

bool TableReader::number(const char* key, double& out, double lo, double hi, const char* unit) {
  accept(key);
  if (!has(key)) return false;
  lua_->getField(index_, key);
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
  lua_->getField(index_, key);
  int isint = 0;  // a number only: lua_tointegerx would also take the string "7"
  const lua_Integer v = lua_type(L_, -1) == LUA_TNUMBER ? lua_tointegerx(L_, -1, &isint) : 0;
  lua_pop(L_, 1);
  if (!isint || v < lo || v > hi)
    fail(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  out = v;
  return true;
}

bool TableReader::boolean(const char* key, bool& out) {
  accept(key);
  if (!has(key)) return false;
  lua_->getField(index_, key);
  const bool ok = lua_isboolean(L_, -1);
  out = lua_toboolean(L_, -1);
  lua_pop(L_, 1);
  if (!ok) fail(key, "true or false");
  return true;
}

bool TableReader::string(const char* key, std::string& out) {
  accept(key);
  if (!has(key)) return false;
  lua_->getField(index_, key);
  const bool ok = lua_type(L_, -1) == LUA_TSTRING;
  if (ok) out = luaString(L_, -1);
  lua_pop(L_, 1);
  if (!ok) fail(key, "a string");
  if (out.find('\0') != std::string::npos) fail(key, "a string without NUL bytes");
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

bool TableReader::numberList(const char* key, std::vector<double>& out, double lo, double hi,
                             bool ascending, const char* unit) {
  if (!pushTable(key)) return false;
  std::vector<double> v;
  const int n = static_cast<int>(lua_rawlen(L_, -1));
  char what[160];
  std::snprintf(what, sizeof what, "a non-empty list of numbers in [%g, %g]%s%s%s", lo, hi,
                *unit ? " " : "", unit, ascending ? ", strictly ascending" : "");
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L_, -1, i);
    const bool num = lua_type(L_, -1) == LUA_TNUMBER;
    const double x = num ? lua_tonumber(L_, -1) : 0;
    lua_pop(L_, 1);
    if (!num || !std::isfinite(x) || x < lo || x > hi ||
        (ascending && !v.empty() && x <= v.back())) {
      lua_pop(L_, 1);
      fail(key, what);
    }
    v.push_back(x);
  }
  // a table with other keys is not a list
  lua_pushnil(L_);
  int entries = 0;
  while (lua_next(L_, -2) != 0) {
    lua_pop(L_, 1);
    ++entries;
  }
  lua_pop(L_, 1);
  if (v.empty() || entries != n) fail(key, what);
  out = v;
  return true;
}

bool TableReader::stringList(const char* key, std::vector<std::string>& out,
                             const std::string& expected) {
  if (!pushTable(key)) return false;
  std::vector<std::string> v;
  const int n = static_cast<int>(lua_rawlen(L_, -1));
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L_, -1, i);
    if (lua_type(L_, -1) != LUA_TSTRING) {
      lua_pop(L_, 2);
      fail(key, expected);
    }
    v.emplace_back(lua_tostring(L_, -1));
    lua_pop(L_, 1);
  }
  lua_pop(L_, 1);
  out = std::move(v);
  return true;
}

int TableReader::forEachItem(const char* key, const std::function<void(int)>& f) {
  if (!pushTable(key)) return -1;
  const int n = static_cast<int>(lua_rawlen(L_, -1));
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L_, -1, i);
    f(i);
    lua_pop(L_, 1);
  }
  lua_pop(L_, 1);
  return n;
}

bool TableReader::pushTable(const char* key) {
  accept(key);
  if (!has(key)) return false;
  lua_->getField(index_, key);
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
      key = luaString(L_, -1);
    else
      key.append("[").append(luaL_typename(L_, -1)).append(" key]");
    if (std::find(accepted_.begin(), accepted_.end(), key) == accepted_.end()) {
      lua_pop(L_, 1);
      for (const std::string& a : accepted_)
        if (isNear(key, a))
          throw InputError(where(key.c_str()) + "unknown key '" + path_ + "." + shownKey(key) +
                           "' (did you mean '" + a + "'?)");
      std::string list;
      for (const auto& a : std::set<std::string>(accepted_.begin(), accepted_.end()))
        list += (list.empty() ? "" : ", ") + a;
      throw InputError(where(key.c_str()) + "unknown key '" + path_ + "." + shownKey(key) +
                       "' (expected one of: " + list + ")");
    }
  }
}

void TableReader::popTable() const { lua_pop(L_, 1); }

}  // namespace hapsim::scenarios
