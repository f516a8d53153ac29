#include "scenarios/sweep.h"

#include <lua.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/input_error.h"
#include "planner/registry.h"
#include "scenarios/lua_state.h"
#include "scenarios/table_reader.h"

namespace hapsim::scenarios {

namespace fs = std::filesystem;

namespace {

// a value at the top of the stack as override text
std::string literal(lua_State* L) {
  if (lua_isinteger(L, -1)) return std::to_string(lua_tointeger(L, -1));
  if (lua_type(L, -1) == LUA_TNUMBER) {
    char s[64];
    std::snprintf(s, sizeof s, "%.17g", lua_tonumber(L, -1));
    return s;
  }
  if (lua_isboolean(L, -1)) return lua_toboolean(L, -1) ? "true" : "false";
  if (lua_type(L, -1) == LUA_TSTRING) return lua_tostring(L, -1);
  return "";
}

std::string safeName(const std::string& s) {
  std::string out;
  for (char c : s)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return out;
}

std::vector<uint64_t> readSeeds(TableReader& t) {
  std::vector<uint64_t> seeds;
  if (!t.pushTable("seeds")) return {1};
  lua_State* L = t.L();
  const int n = static_cast<int>(lua_rawlen(L, -1));
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 0) {
      lua_pop(L, 2);
      t.fail("seeds", "a list of integers >= 0");
    }
    seeds.push_back(static_cast<uint64_t>(lua_tointeger(L, -1)));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  if (seeds.empty()) t.fail("seeds", "a non-empty list of integers");
  return seeds;
}

std::string resolveScenario(TableReader& t, const fs::path& dir, const std::string& rel) {
  const std::string path = (dir / rel).lexically_normal().string();
  if (!fs::exists(path)) t.fail("scenario", "an existing scenario file (" + path + " not found)");
  return path;
}

// a `set` table {["key.path"] = value}, sorted by key (pairs() order is not fixed: sorted for a
// deterministic command line); empty when absent
std::vector<Override> readSet(TableReader& r) {
  std::vector<Override> overrides;
  lua_State* L = r.L();
  if (!r.pushTable("set")) return overrides;
  lua_pushnil(L);
  while (lua_next(L, -2) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) {
      lua_pop(L, 3);
      r.fail("set", "a table of {[\"key.path\"] = value}");
    }
    overrides.push_back({lua_tostring(L, -2), literal(L)});
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  std::sort(overrides.begin(), overrides.end(),
            [](const Override& a, const Override& b) { return a.path < b.path; });
  return overrides;
}

// a list of strings under `key` (absent: empty)
std::vector<std::string> readStrings(TableReader& t, const char* key) {
  std::vector<std::string> out;
  if (!t.pushTable(key)) return out;
  lua_State* L = t.L();
  for (int i = 1; i <= static_cast<int>(lua_rawlen(L, -1)); ++i) {
    lua_rawgeti(L, -1, i);
    if (lua_type(L, -1) != LUA_TSTRING) {
      lua_pop(L, 2);
      t.fail(key, "a list of strings");
    }
    out.emplace_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return out;
}

void addRuns(SweepSpec& s, const std::string& label, const std::string& scenario,
             const std::vector<Override>& overrides, const std::vector<uint64_t>& seeds) {
  for (uint64_t seed : seeds)
    s.runs.push_back({label + "-s" + std::to_string(seed), label, scenario, overrides, seed});
}

}  // namespace

SweepSpec withSeeds(const SweepSpec& spec, const std::vector<uint64_t>& seeds,
                    const std::string& flag) {
  if (seeds.empty()) throw InputError(flag + ": expected at least one seed");
  for (std::size_t i = 0; i < seeds.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (seeds[i] == seeds[j])
        throw InputError(flag + ": seed " + std::to_string(seeds[i]) +
                         " is given twice (expected each seed once)");
  SweepSpec out = spec;
  out.runs.clear();
  std::set<std::string> done;
  for (const SweepRun& r : spec.runs) {
    if (!done.insert(r.group).second) continue;
    addRuns(out, r.group, r.scenario, r.overrides, seeds);
  }
  return out;
}

SweepSpec loadSweep(const std::string& path) {
  LuaState lua;
  lua.runFile(path);
  lua_State* L = lua.L();
  if (!lua_istable(L, -1))
    throw InputError(path + ": expected the script to return a sweep table, got " +
                     luaL_typename(L, -1));
  const fs::path dir = fs::path(path).parent_path();
  SweepSpec s;
  s.file = path;
  s.name = fs::path(path).stem().string();
  TableReader t(lua, -1, "sweep");
  t.string("name", s.name);

  if (t.pushTable("runs")) {
    const int n = static_cast<int>(lua_rawlen(L, -1));
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      TableReader r(lua, -1, "sweep.runs[" + std::to_string(i) + "]");
      std::string rel;
      if (!r.string("scenario", rel)) r.fail("scenario", "a scenario file (scenario is required)");
      const std::string scenario = resolveScenario(r, dir, rel);
      std::string label = fs::path(rel).stem().string() + "-" + std::to_string(i);
      r.string("label", label);
      const std::vector<Override> overrides = readSet(r);
      const std::vector<uint64_t> seeds = readSeeds(r);
      r.finish();
      addRuns(s, safeName(label), scenario, overrides, seeds);
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }

  if (t.pushTable("grid")) {
    TableReader g(lua, -1, "sweep.grid");
    std::vector<std::string> scenarios;
    if (!g.pushTable("scenarios")) g.fail("scenarios", "a list of scenario files");
    for (int i = 1; i <= static_cast<int>(lua_rawlen(L, -1)); ++i) {
      lua_rawgeti(L, -1, i);
      if (lua_type(L, -1) != LUA_TSTRING) g.fail("scenarios", "a list of scenario files");
      scenarios.emplace_back(lua_tostring(L, -1));
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
    // params: key -> list of values; combinations in sorted key order
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    if (g.pushTable("params")) {
      lua_pushnil(L);
      while (lua_next(L, -2) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING || !lua_istable(L, -1))
          g.fail("params", "a table {[\"key.path\"] = {values...}}");
        std::vector<std::string> values;
        for (int i = 1; i <= static_cast<int>(lua_rawlen(L, -1)); ++i) {
          lua_rawgeti(L, -1, i);
          values.push_back(literal(L));
          lua_pop(L, 1);
        }
        axes.push_back({lua_tostring(L, -2), values});
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
      std::sort(axes.begin(), axes.end());
    }
    const std::vector<uint64_t> seeds = readSeeds(g);
    g.finish();
    for (const std::string& rel : scenarios) {
      const std::string scenario = resolveScenario(g, dir, rel);
      // odometer over the axes
      std::vector<size_t> idx(axes.size(), 0);
      for (bool more = true; more;) {
        std::vector<Override> overrides;
        std::string label = fs::path(rel).stem().string();
        for (size_t a = 0; a < axes.size(); ++a) {
          if (axes[a].second.empty()) continue;
          overrides.push_back({axes[a].first, axes[a].second[idx[a]]});
          // appended piece by piece: gcc 12 warns falsely on "lit" + std::string&&
          label += '_';
          label += axes[a].first.substr(axes[a].first.rfind('.') + 1);
          label += '=';
          label += axes[a].second[idx[a]];
        }
        addRuns(s, safeName(label), scenario, overrides, seeds);
        more = false;
        for (size_t a = 0; a < axes.size(); ++a) {
          if (++idx[a] < axes[a].second.size()) {
            more = true;
            break;
          }
          idx[a] = 0;
        }
      }
    }
    lua_pop(L, 1);
  }
  t.finish();
  if (s.runs.empty())
    throw InputError(path + ": the sweep has no runs (expected `runs` or `grid`)");
  std::set<std::string> ids;
  for (const SweepRun& r : s.runs)
    if (!ids.insert(r.id).second)
      throw InputError(path + ": two runs share the id '" + r.id + "' (give them labels)");
  return s;
}

BenchmarkSpec loadBenchmark(const std::string& path, const std::vector<std::string>& planners) {
  LuaState lua;
  lua.runFile(path);
  lua_State* L = lua.L();
  if (!lua_istable(L, -1))
    throw InputError(path + ": expected the script to return a benchmark table, got " +
                     luaL_typename(L, -1));
  const fs::path dir = fs::path(path).parent_path();
  BenchmarkSpec b;
  b.name = fs::path(path).stem().string();
  TableReader t(lua, -1, "benchmark");
  t.string("name", b.name);
  b.planners = readStrings(t, "planners");
  if (!planners.empty()) b.planners = planners;
  if (b.planners.empty()) t.fail("planners", "a non-empty list of planner names");
  for (size_t i = 0; i < b.planners.size(); ++i) {
    const std::string& p = b.planners[i];
    if (std::find(b.planners.begin(), b.planners.begin() + static_cast<long>(i), p) !=
        b.planners.begin() + static_cast<long>(i)) {
      if (!planners.empty()) throw InputError("--planners: '" + p + "' is listed twice");
      t.fail("planners", "each planner once ('" + p + "' is listed twice)");
    }
    if (planner::findPlanner(p)) continue;
    const std::string msg =
        "planner '" + p + "' is not known: expected one of " + planner::plannerNames();
    if (!planners.empty()) throw InputError("--planners " + p + ": " + msg);
    t.fail("planners", "registered planner names (" + msg + ")");
  }
  const std::vector<uint64_t> seeds = readSeeds(t);
  const std::vector<Override> common = readSet(t);
  struct Task {
    std::string name, scenario;
    std::vector<Override> set;
  };
  std::vector<Task> tasks;
  if (!t.pushTable("tasks")) t.fail("tasks", "a list of {name = ..., scenario = ...}");
  const int n = static_cast<int>(lua_rawlen(L, -1));
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    if (!lua_istable(L, -1)) {
      lua_pop(L, 2);
      t.fail("tasks", "a list of tables {name = ..., scenario = ...}");
    }
    TableReader r(lua, -1, "benchmark.tasks[" + std::to_string(i) + "]");
    Task task;
    if (!r.string("scenario", task.scenario))
      r.fail("scenario", "a scenario file (scenario is required)");
    task.scenario = resolveScenario(r, dir, task.scenario);
    if (!r.string("name", task.name)) r.fail("name", "a task name (name is required)");
    if (task.name.empty() || safeName(task.name) != task.name)
      r.fail("name", "letters, digits, '-' and '.' only");
    task.set = readSet(r);
    r.finish();
    tasks.push_back(std::move(task));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  t.finish();
  if (tasks.empty()) throw InputError(path + ": the benchmark has no tasks");

  b.sweep.file = path;
  b.sweep.name = b.name;
  std::set<std::string> names;
  for (const Task& task : tasks) {
    if (!names.insert(task.name).second)
      throw InputError(path + ": two tasks share the name '" + task.name + "'");
    b.tasks.push_back(task.name);
    for (const std::string& p : b.planners) {
      std::vector<Override> overrides = common;
      overrides.insert(overrides.end(), task.set.begin(), task.set.end());
      overrides.push_back({"planner.name", p});
      const std::string group = task.name + "-" + p;
      for (uint64_t seed : seeds) {
        b.sweep.runs.push_back(
            {group + "-s" + std::to_string(seed), group, task.scenario, overrides, seed});
        b.runs.push_back({task.name, p});
      }
    }
  }
  return b;
}

}  // namespace hapsim::scenarios
