#include "scenarios/validation/spec.h"

#include <lua.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <set>

#include "core/hash.h"
#include "core/input_error.h"
#include "scenarios/lua_state.h"
#include "scenarios/table_reader.h"
#include "scenarios/vehicle_schema.h"

namespace hapsim::scenarios {

namespace fs = std::filesystem;

namespace {

// default α grid (deg) and β grid
constexpr double kDefaultAlphaDeg[] = {10, 15, 20, 25, 30, 35, 40, 45};
constexpr double kDefaultBeta[] = {1.6, 2.4, 3.2, 4.8, 8.0};
// default candidate start points per edge asked for
constexpr long long kCandidatesPerEdge = 20;

// the value on top of the Lua stack: a vehicle preset's name or a vehicle table
engine::VehicleDef readVehicleValue(const LuaState& lua, const std::string& path,
                                    const std::string& where) {
  lua_State* L = lua.L();
  if (lua_type(L, -1) == LUA_TSTRING) return vehiclePreset(lua_tostring(L, -1), where + path);
  if (!lua_istable(L, -1))
    throw InputError(where + path + ": expected a vehicle preset name or table, got " +
                     luaL_typename(L, -1));
  TableReader r(lua, -1, path);
  return readVehicle(r);
}

void readVehicles(TableReader& t, ValidateSpec& s) {
  if (t.has("vehicle") && t.has("vehicles"))
    t.fail("vehicles", "either vehicle or vehicles, not both");
  if (t.has("vehicle")) {
    t.push("vehicle");
    s.vehicles = {readVehicleValue(t.lua(), "validate.vehicle", t.where("vehicle"))};
    t.popTable();
  } else {
    std::vector<engine::VehicleDef> list;
    const int n = t.forEachItem("vehicles", [&](int i) {
      list.push_back(readVehicleValue(t.lua(), "validate.vehicles[" + std::to_string(i) + "]",
                                      t.where("vehicles")));
    });
    if (n == 0) t.fail("vehicles", "a non-empty list of vehicle presets or tables");
    if (n > 0) s.vehicles = std::move(list);
  }
  std::set<std::string> names;
  for (size_t i = 0; i < s.vehicles.size(); ++i)
    if (!names.insert(s.vehicles[i].name).second)
      t.fail("vehicles", "vehicles with distinct names (two are called \"" + s.vehicles[i].name +
                             "\"; set name = ... in the tables)");
}

void readTerrains(TableReader& t, ValidateSpec& s, const fs::path& dir) {
  std::set<std::string> names;
  const int n = t.forEachItem("terrains", [&](int i) {
    TableReader r(t.lua(), -1, "validate.terrains[" + std::to_string(i) + "]");
    ValidateTerrain vt;
    r.string("name", vt.name);
    r.number("z_scale", vt.z_scale, 0.01, 100);
    readTerrainTable(r, vt.terrain, dir.string());
    r.finish();
    if (vt.name.empty())
      vt.name = vt.terrain.generate ? vt.terrain.generate->kind
                                    : fs::path(vt.terrain.file).stem().string();
    for (char& c : vt.name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    if (!vt.terrain.generate && !fs::exists(vt.terrain.file))
      r.fail("file", "an existing terrain file (" + vt.terrain.file + " not found)");
    if (!names.insert(vt.name).second)
      r.fail("name", "a name no other terrain has (set name = ...)");
    s.terrains.push_back(std::move(vt));
  });
  if (n < 0) t.fail("terrains", "a non-empty list of terrain tables (terrains is required)");
  if (n == 0) t.fail("terrains", "a non-empty list of terrain tables");
}

ValidateSpec readSpec(LuaState& lua, const fs::path& dir) {
  lua_State* L = lua.L();
  if (!lua_istable(L, -1))
    throw InputError(lua.chunkName() + ": expected the script to return a validation table, got " +
                     luaL_typename(L, -1));
  ValidateSpec s;
  s.file = lua.chunkName();
  s.source = lua.sourceText();
  s.modules = lua.modules();
  s.name = fs::path(s.file).stem().string();
  TableReader t(lua, -1, "validate");
  t.string("name", s.name);
  long long v = 0;
  if (t.integer("seed", v, 0, (1LL << 53))) s.seed = static_cast<uint64_t>(v);
  readVehicles(t, s);
  readSensing(t, "validate", s.lidar, s.map);
  withTable(t, "planner", [&](TableReader& r) { s.planner = readPlanner(r); });
  readTerrains(t, s, dir);

  s.length = s.planner.params.step;
  withTable(t, "edges", [&](TableReader& r) {
    if (r.integer("count", v, 1, 1'000'000)) s.count = static_cast<int>(v);
    r.number("length", s.length, 0.05, 20, "m");
    if (r.integer("headings", v, 1, 64)) s.headings = static_cast<int>(v);
    r.numberList("speeds", s.speeds, 0.01, 10, false, "m/s");
    r.numberList("slope_bins_deg", s.slope_bins_deg, 0, 90, true, "deg");
    r.numberList("roughness_bins", s.roughness_bins, 0, 10, true, "m");
    r.integer("candidates", s.candidates, 1, 100'000'000);
    r.number("margin", s.margin, 0, 1000, "m");
    if (s.slope_bins_deg.size() < 2) r.fail("slope_bins_deg", "at least two bin edges");
    if (s.roughness_bins.size() < 2) r.fail("roughness_bins", "at least two bin edges");
  });
  if (s.candidates == 0) s.candidates = kCandidatesPerEdge * s.count;
  withTable(t, "sense", [&](TableReader& r) {
    const double reach = 0.5 * std::min(s.map.width, s.map.height);
    r.number("from", s.sense_from, 0, reach, "m");
    r.number("to", s.sense_to, 0, reach, "m");
    r.number("step", s.sense_step, 0.01, reach, "m");
    r.boolean("blind_fill_start_only", s.sense_blind_fill_start_only);
    if (s.sense_to > s.sense_from) r.fail("to", "a distance no larger than sense.from");
  });
  withTable(t, "grid", [&](TableReader& r) {
    std::vector<double> deg;
    if (r.has("slope_max") && r.has("slope_max_deg"))
      r.fail("slope_max", "either slope_max (ratios) or slope_max_deg, not both");
    if (r.numberList("slope_max_deg", deg, 0.1, 89, true, "deg"))
      for (double d : deg) s.slope_max.push_back(planner::slopeFromDeg(d));
    r.numberList("slope_max", s.slope_max, 0.001, kNoSlopeLimit, true);
    r.numberList("slope_sum_max", s.slope_sum_max, 0.001, 1e6, true);
  });
  if (s.slope_max.empty())
    for (double d : kDefaultAlphaDeg) s.slope_max.push_back(planner::slopeFromDeg(d));
  if (s.slope_sum_max.empty())
    s.slope_sum_max.assign(std::begin(kDefaultBeta), std::end(kDefaultBeta));
  withTable(t, "drive", [&](TableReader& r) {
    r.number("settle_s", s.settle_s, 0, 10, "s");
    r.number("slip_max", s.slip_max, 0.001, 10, "m");
    r.number("hold_s", s.hold_s, 0, 10, "s");
    r.number("time_factor", s.time_factor, 1, 100);
    engine::MonitorDef& m = s.monitor;
    r.number("roll_limit_deg", m.roll_limit_deg, 1, 180, "deg");
    r.number("pitch_limit_deg", m.pitch_limit_deg, 1, 180, "deg");
  });
  t.boolean("rigs", s.rigs);
  t.number("confidence", s.confidence, 0.5, 0.9999);
  t.number("max_false_accept", s.max_false_accept, 1e-6, 1);
  std::vector<std::string> scenarios;
  t.stringList("closed_loop", scenarios, "a list of scenario files");
  for (const std::string& file : scenarios) {
    const std::string path = (dir / file).lexically_normal().string();
    if (!fs::exists(path))
      t.fail("closed_loop", "existing scenario files (" + path + " not found)");
    s.closed_loop.push_back(path);
  }
  t.finish();
  lua_pop(L, 1);
  return s;
}

}  // namespace

double ValidateSpec::slipMax(const engine::VehicleDef& vehicle) const {
  if (slip_max > 0) return slip_max;
  return std::max(0.05, planner.params.footprint_half_width - 0.5 * vehicle.width);
}

std::vector<double> ValidateSpec::senseDistances() const {
  std::vector<double> out;
  const int n = static_cast<int>(std::floor((sense_from - sense_to) / sense_step + 1e-9));
  for (int i = 0; i <= n; ++i) out.push_back(sense_from - i * sense_step);
  if (out.back() > sense_to + 1e-9) out.push_back(sense_to);
  return out;
}

std::string ValidateSpec::hash() const {
  Fnv1a h;
  h.bytes(source.data(), source.size());
  for (const LuaModule& m : modules) {
    h.value(m.name.size());  // lengths keep the concatenation unambiguous
    h.bytes(m.name.data(), m.name.size());
    h.value(m.text.size());
    h.bytes(m.text.data(), m.text.size());
  }
  h.value(seed);
  return h.hex();
}

ValidateSpec loadValidateSpec(const std::string& path) {
  LuaState lua;
  lua.runFile(path);
  return readSpec(lua, fs::path(path).parent_path());
}

ValidateSpec loadValidateSpecString(const std::string& code, const std::string& name,
                                    const std::string& dir) {
  LuaState lua;
  lua.runString(code, name, dir);
  return readSpec(lua, dir);
}

}  // namespace hapsim::scenarios
