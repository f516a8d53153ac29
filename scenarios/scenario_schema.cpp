// Reading a scenario script against its schema (scenario.h, docs/lua-api.md).

#include <lua.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/input_error.h"
#include "engine/terrain_raster.h"
#include "engine/terrain_shape.h"
#include "engine/terrain_stats.h"
#include "engine/text.h"
#include "scenarios/lua_hooks.h"
#include "scenarios/scenario.h"
#include "scenarios/table_reader.h"
#include "scenarios/vehicle_schema.h"

namespace hapsim::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr double kBig = 1e6;  // sanity bound for coordinates (m)

// --- small readers for sub-tables -----------------------------------------------------------

// the number of keys of the table at `index` (a list's length when it has no holes)
int tableSize(lua_State* L, int index) {
  index = lua_absindex(L, index);
  int n = 0;
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    lua_pop(L, 1);
    ++n;
  }
  return n;
}

std::string fmtNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Eigen::Vector2d readXY(TableReader& t) {
  Eigen::Vector2d p(NAN, NAN);
  if (!t.number("x", p.x(), -kBig, kBig, "m")) t.fail("x", "a number (m): x is required");
  if (!t.number("y", p.y(), -kBig, kBig, "m")) t.fail("y", "a number (m): y is required");
  return p;
}

void readGenerate(TableReader& t, engine::TerrainGenOptions& g) {
  std::string kind;
  if (!t.has("kind"))
    t.fail("kind",
           "a terrain kind (hills, forest, ramp, tilt_table, flat, pits, terrace, knife_ridge, "
           "boulders)");
  t.choice("kind", kind,
           {"hills", "forest", "ramp", "tilt_table", "flat", "pits", "terrace", "knife_ridge",
            "boulders"});
  g.kind = kind;
  long long seed = 0;
  if (t.integer("seed", seed, 0, (1LL << 53))) g.seed = static_cast<uint64_t>(seed);
  // broad limits here (a wrong type or a wild value names its line); the generator's own checks
  // (per kind, against size and each other) follow below with the same line
  constexpr double kMax = 2000;  // m
  double v = 0;
  if (t.number("resolution", v, 0.01, 10, "m")) g.resolution = v;
  if (t.number("angle_deg", v, 0, 89, "deg")) g.angle_deg = v;
  t.number("length", g.length, 0.5, 1000, "m");
  t.number("width", g.width, 0.5, 1000, "m");
  if (t.number("size", v, 0.5, kMax, "m")) g.size = v;
  t.number("amplitude", g.amplitude, 0, kMax, "m");
  long long n = 0;
  if (t.integer("count", n, 1, 100000)) g.count = static_cast<int>(n);
  t.number("pit_size", g.pit_size, 0, kMax, "m");
  t.number("depth", g.depth, 0, kMax, "m");
  t.number("ramp_deg", g.ramp_deg, 0, 89, "deg");
  if (t.integer("steps", n, 1, 100000)) g.steps = static_cast<int>(n);
  t.number("step_height", g.step_height, 0, kMax, "m");
  t.number("ramp_width", g.ramp_width, 0, kMax, "m");
  t.number("height", g.height, 0, kMax, "m");
  t.number("crest_width", g.crest_width, 0, kMax, "m");
  t.number("pass_width", g.pass_width, 0, kMax, "m");
  t.number("radius_min", g.radius_min, 0, kMax, "m");
  t.number("radius_max", g.radius_max, 0, kMax, "m");
  t.number("height_min", g.height_min, 0, kMax, "m");
  t.number("height_max", g.height_max, 0, kMax, "m");
  if (const auto p = engine::checkTerrainGen(g)) {
    if (t.has(p->field.c_str())) t.fail(p->field.c_str(), p->expected);
    // a default that clashes with the fields given: name it, at the table's line
    std::ostringstream os;
    os << t.where("kind") << t.path() << "." << p->field << " = " << p->value
       << " (the default): expected " << p->expected;
    throw InputError(os.str());
  }
}

// placement, and the keys that go with it: x, y on the ground, or offset in world coordinates
void readPlacement(TableReader& t, ObstacleSpec& o) {
  std::string placement;
  t.choice("placement", placement, {"ground", "world"});
  o.placement = placement == "world" ? Placement::kWorld : Placement::kGround;
  if (o.placement == Placement::kWorld) {
    if (o.kind != "mesh")
      t.fail("placement", "\"ground\" for kind = \"" + o.kind +
                              "\" (placement = \"world\" applies to kind = \"mesh\")");
    for (const char* key : {"x", "y"})
      if (t.has(key))
        t.fail(key, std::string("no ") + key +
                        " with placement = \"world\": the mesh keeps its file coordinates; move "
                        "it with offset = {x, y, z}");
    withTable(t, "offset", [&](TableReader& r) {
      // a key left out (or a list {1, 2, 3}) is named at the offset's line
      for (const char* key : {"x", "y", "z"})
        if (!r.has(key))
          t.fail("offset",
                 std::string("{x = .., y = .., z = ..} (m), all three; ") + key + " is missing");
      r.number("x", o.offset.x(), -kBig, kBig, "m");
      r.number("y", o.offset.y(), -kBig, kBig, "m");
      r.number("z", o.offset.z(), -kBig, kBig, "m");
    });
    return;
  }
  if (t.has("offset"))
    t.fail("offset",
           "no offset with placement = \"ground\" (x, y set the obstacle on the ground; offset "
           "goes with placement = \"world\")");
  const Eigen::Vector2d p = readXY(t);
  o.x = p.x();
  o.y = p.y();
}

void readObstacle(TableReader& t, ObstacleSpec& o, const fs::path& dir) {
  t.choice("kind", o.kind, {"cylinder", "box", "mesh", "canopy"});
  readPlacement(t, o);
  t.number("yaw", o.yaw, -10, 10, "rad");
  t.number("radius", o.radius, 0.01, 100, "m");
  t.number("height", o.height, 0.01, 1000, "m");
  t.number("size_x", o.size_x, 0.01, 1000, "m");
  t.number("size_y", o.size_y, 0.01, 1000, "m");
  t.number("scale", o.scale, 1e-6, 1e6);
  if (t.string("file", o.file)) o.file = (dir / o.file).lexically_normal().string();
  if (o.kind == "mesh" && o.file.empty()) t.fail("file", "a mesh file for kind = \"mesh\"");
  t.number("trunk_radius", o.trunk_radius, 0.01, 100, "m");
  t.number("canopy_base", o.canopy_base, 0.01, 1000, "m");
  t.number("canopy_top", o.canopy_top, 0.01, 1000, "m");
  t.number("canopy_radius", o.canopy_radius, 0.01, 100, "m");
  if (o.kind == "canopy") {
    // name the key the script gave (the other is its default)
    if (!(o.canopy_top > o.canopy_base)) {
      if (t.has("canopy_top"))
        t.fail("canopy_top", "a height above canopy_base = " + fmtNumber(o.canopy_base) + " m");
      t.fail("canopy_base", "a height below canopy_top = " + fmtNumber(o.canopy_top) + " m");
    }
    if (!(o.canopy_radius > o.trunk_radius)) {
      if (t.has("canopy_radius"))
        t.fail("canopy_radius",
               "a radius above trunk_radius = " + fmtNumber(o.trunk_radius) + " m");
      t.fail("trunk_radius", "a radius below canopy_radius = " + fmtNumber(o.canopy_radius) + " m");
    }
  }
}

// raster-only keys (size, height_range, region, resample); an error on a mesh or generator
void readRasterKeys(TableReader& t, TerrainSpec& s) {
  engine::RasterLoadOptions& r = s.load.raster;
  withTable(t, "size", [&](TableReader& o) {
    Eigen::Vector2d v(NAN, NAN);
    if (!o.number("x", v.x(), 1e-6, kBig, "m")) o.fail("x", "a length (m): size = {x, y}");
    if (!o.number("y", v.y(), 1e-6, kBig, "m")) o.fail("y", "a length (m): size = {x, y}");
    r.size = v;
  });
  withTable(t, "height_range", [&](TableReader& o) {
    Eigen::Vector2d v(NAN, NAN);
    if (!o.number("min", v.x(), -kBig, kBig, "m"))
      o.fail("min", "a height (m): height_range = {min, max}");
    if (!o.number("max", v.y(), -kBig, kBig, "m"))
      o.fail("max", "a height (m): height_range = {min, max}");
    if (!(v.x() < v.y())) o.fail("max", "a height above min (" + std::to_string(v.x()) + " m)");
    r.height_range = v;
  });
  withTable(t, "region", [&](TableReader& o) {
    Eigen::Vector2d lo(NAN, NAN), hi(NAN, NAN);
    const char* what = "a coordinate (m): region = {x_min, y_min, x_max, y_max}";
    if (!o.number("x_min", lo.x(), -kBig, kBig, "m")) o.fail("x_min", what);
    if (!o.number("y_min", lo.y(), -kBig, kBig, "m")) o.fail("y_min", what);
    if (!o.number("x_max", hi.x(), -kBig, kBig, "m")) o.fail("x_max", what);
    if (!o.number("y_max", hi.y(), -kBig, kBig, "m")) o.fail("y_max", what);
    if (!(lo.x() < hi.x())) o.fail("x_max", "a coordinate above x_min");
    if (!(lo.y() < hi.y())) o.fail("y_max", "a coordinate above y_min");
    r.region = Eigen::AlignedBox2d(lo, hi);
  });
  double spacing = 0;
  if (t.number("resample", spacing, 1e-4, 1e4, "m")) r.resample = spacing;
  if (!r.any()) return;
  for (const char* key : {"size", "height_range", "region", "resample"})
    if (t.has(key) && (s.file.empty() || !engine::isRasterPath(s.file)))
      t.fail(key, "no " + std::string(key) +
                      ": it applies to raster terrain files only (.png .bmp .tif .asc ...)");
}

// a list of glob patterns (obstacle_names, ground_names): strings with * and ?, nothing else
void readNamePatterns(TableReader& t, const char* key, std::vector<std::string>& out) {
  const std::string expected =
      "a list of name patterns (strings; * matches any run, ? one character), e.g. {\"panel*\", "
      "\"pipe_?\"}";
  if (!t.has(key)) {
    t.accept(key);
    return;
  }
  if (t.type(key) != LUA_TTABLE) t.fail(key, expected);
  t.pushTable(key);
  lua_State* L = t.L();
  const auto n = static_cast<lua_Integer>(lua_rawlen(L, -1));
  // every key is 1..n: no holes, no named fields
  lua_Integer keys = 0;
  lua_pushnil(L);
  while (lua_next(L, -2) != 0) {
    lua_pop(L, 1);
    ++keys;
  }
  if (keys != n) {
    t.popTable();
    t.fail(key, expected);
  }
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    const int type = lua_type(L, -1);
    const bool ok = type == LUA_TSTRING && lua_rawlen(L, -1) > 0;
    std::string value;
    if (type == LUA_TSTRING) {
      value = lua_tostring(L, -1);
    } else if (type == LUA_TNUMBER || type == LUA_TBOOLEAN) {
      value = luaL_tolstring(L, -1, nullptr);
      lua_pop(L, 1);  // the string luaL_tolstring pushed
    } else {
      value = std::string("<") + luaL_typename(L, -1) + ">";
    }
    lua_pop(L, 1);
    if (!ok) {
      t.popTable();
      throw InputError(t.where(key) + t.childPath(key) + "[" + std::to_string(i) +
                       "] = " + (type == LUA_TSTRING ? "\"" + value + "\"" : value) +
                       ": expected a non-empty string (a name pattern with * and ?)");
    }
    out.push_back(value);
  }
  t.popTable();
}

void readTerrain(TableReader& t, TerrainSpec& s, const fs::path& dir) {
  if (t.string("file", s.file)) s.file = (dir / s.file).lexically_normal().string();
  t.number("scale", s.load.scale, 1e-9, 1e9);
  std::string up;
  if (t.choice("up_axis", up, {"auto", "y", "z"}))
    s.load.up_axis = up == "y"   ? engine::UpAxis::kY
                     : up == "z" ? engine::UpAxis::kZ
                                 : engine::UpAxis::kAuto;
  withTable(t, "offset", [&](TableReader& o) {
    o.number("x", s.load.offset.x(), -kBig, kBig, "m");
    o.number("y", s.load.offset.y(), -kBig, kBig, "m");
    o.number("z", s.load.offset.z(), -kBig, kBig, "m");
  });
  readRasterKeys(t, s);
  t.number("friction", s.friction, 0, 5);
  withTable(t, "generate", [&](TableReader& g) {
    s.generate.emplace();
    readGenerate(g, *s.generate);
  });
  if (s.file.empty() == !s.generate)
    t.fail("file", "exactly one of terrain.file and terrain.generate");
  for (const char* key : {"scale", "offset", "up_axis"})
    if (s.generate && t.has(key))
      t.fail(key, "no " + std::string(key) +
                      " with terrain.generate: it applies to a terrain file (a generator's "
                      "size and heights are set in generate)");
  readNamePatterns(t, "obstacle_names", s.load.obstacle_names);
  readNamePatterns(t, "ground_names", s.load.ground_names);
  for (const char* key : {"obstacle_names", "ground_names"})
    if (t.has(key) && (s.generate || engine::isRasterPath(s.file)))
      t.fail(key, "no " + std::string(key) +
                      ": it names meshes in a mesh terrain file (.obj .ply .stl .dae .gltf .glb)");
  if (t.pushTable("obstacles")) {
    const lua_Unsigned len = lua_rawlen(t.L(), -1);
    if (len > static_cast<lua_Unsigned>(engine::kMaxObstacles)) {
      t.popTable();
      t.fail("obstacles", "at most " + std::to_string(engine::kMaxObstacles) +
                              " obstacles (a LiDAR ray's target is 16 bits), not " +
                              std::to_string(len));
    }
    const int n = static_cast<int>(len);
    if (tableSize(t.L(), -1) != n) {
      t.popTable();
      t.fail("obstacles", "a list {{kind = ..}, ...} with no holes and no named keys");
    }
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(t.L(), -1, i);
      TableReader o(t.lua(), -1, t.childPath("obstacles") + "[" + std::to_string(i) + "]");
      ObstacleSpec spec;
      readObstacle(o, spec, dir);
      o.finish();
      s.obstacles.push_back(spec);
      lua_pop(t.L(), 1);
    }
    lua_pop(t.L(), 1);
  }
}

void readLidar(TableReader& t, engine::LidarDef& d) {
  std::string preset;
  if (t.choice("preset", preset, {"vlp16", "os32"}))
    d = preset == "os32" ? engine::os32() : engine::vlp16();
  long long v = 0;
  if (t.integer("beams", v, 1, 256)) d.beams = static_cast<int>(v);
  t.number("vertical_min_deg", d.vertical_min_deg, -90, 90, "deg");
  t.number("vertical_max_deg", d.vertical_max_deg, -90, 90, "deg");
  if (t.integer("azimuth_steps", v, 1, 100000)) d.azimuth_steps = static_cast<int>(v);
  t.number("rate_hz", d.rate_hz, 0.1, 100, "Hz");
  t.number("range_min", d.range_min, 0, 1000, "m");
  t.number("range_max", d.range_max, 0.01, 10000, "m");
  double z = d.mount.translation().z(), x = d.mount.translation().x();
  t.number("mount_height", z, 0, 10, "m");
  t.number("mount_x", x, -10, 10, "m");
  d.mount.translation() = Eigen::Vector3d(x, d.mount.translation().y(), z);
  t.number("range_noise_sigma", d.range_noise_sigma, 0, 10, "m");
  t.number("dropout", d.dropout, 0, 1);
}

void readMap(TableReader& t, engine::ElevationMapDef& d) {
  t.number("width", d.width, 0.5, 1000, "m");
  t.number("height", d.height, 0.5, 1000, "m");
  t.number("resolution", d.resolution, 0.01, 10, "m");
  t.number("fusion_gate", d.fusion_gate, 0, 100, "m");
  long long v = 0;
  if (t.integer("max_count", v, 1, 60000)) d.max_count = static_cast<int>(v);
  // "inf" switches the overhang band off (every return counts, as before it existed)
  std::string inf;
  if (t.type("overhang_clearance") == LUA_TSTRING && t.choice("overhang_clearance", inf, {"inf"}))
    d.overhang_clearance = std::numeric_limits<double>::infinity();
  else
    t.number("overhang_clearance", d.overhang_clearance, 0.01, 1000, "m");
  if (t.integer("overhang_window", v, 0, 10)) d.overhang_window = static_cast<int>(v);
  t.boolean("overhang_rays", d.overhang_rays);
  t.boolean("blind_fill_start_only", d.blind_fill_start_only);
}

void readLimits(TableReader& t, LimitsSpec& l) {
  t.number("sim_time_s", l.sim_time_s, 0.01, 1e6, "s");
  engine::MonitorDef& m = l.monitor;
  t.number("roll_limit_deg", m.roll_limit_deg, 1, 180, "deg");
  t.number("pitch_limit_deg", m.pitch_limit_deg, 1, 180, "deg");
  t.number("stuck_window_s", m.stuck_window_s, 0.1, 1e5, "s");
  t.number("stuck_distance_m", m.stuck_distance_m, 0, 1e3, "m");
}

void readRender(TableReader& t, RenderSpec& r) {
  long long v = 0;
  if (t.integer("width", v, 16, 8192)) r.width = static_cast<int>(v);
  if (t.integer("height", v, 16, 8192)) r.height = static_cast<int>(v);
  if (t.number("every_s", r.every_s, 0, 1e6, "s") && r.every_s > 0 && r.every_s < 0.05)
    t.fail("every_s", "0 (no frames) or a period of at least 0.05 s");
  t.boolean("video", r.video);
  if (t.pushTable("layers")) {
    const int n = static_cast<int>(lua_rawlen(t.L(), -1));
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(t.L(), -1, i);
      if (lua_type(t.L(), -1) != LUA_TSTRING) {
        lua_pop(t.L(), 2);
        t.fail("layers", "a list of layer names (strings)");
      }
      r.layers.emplace_back(lua_tostring(t.L(), -1));
      lua_pop(t.L(), 1);
    }
    lua_pop(t.L(), 1);
  }
}

// a function-valued key: a registry ref, or -1 when absent
int readCallback(TableReader& t, const char* key) {
  t.push(key);
  const int type = lua_type(t.L(), -1);
  if (type == LUA_TNIL) {
    lua_pop(t.L(), 1);
    return -1;
  }
  if (type != LUA_TFUNCTION) {
    lua_pop(t.L(), 1);
    t.fail(key, "a function");
  }
  return luaL_ref(t.L(), LUA_REGISTRYINDEX);
}

// sets table.path = value on the table at the top of the stack, creating sub-tables; reads and
// writes go through the script's metamethods, protected
void applyOverride(const LuaState& lua, const Override& o) {
  lua_State* L = lua.L();
  std::vector<std::string> keys;
  std::stringstream ss(o.path);
  for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
  const std::string where = lua.chunkName() + ": --set " + o.path + "=" + o.value + ": ";
  if (keys.empty() ||
      std::any_of(keys.begin(), keys.end(), [](const auto& k) { return k.empty(); }))
    throw InputError(where + "expected key.path=value with no empty key");
  const int top = lua_gettop(L);
  lua_pushvalue(L, -1);
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    if (lua.getField(-1, keys[i].c_str()) == LUA_TNIL) {
      lua_pop(L, 1);
      lua_newtable(L);
      lua_pushvalue(L, -1);
      lua.setField(-3, keys[i].c_str());
    } else if (i == 0 && lua_type(L, -1) == LUA_TSTRING &&
               (keys[0] == "vehicle" || keys[0] == "lidar")) {
      // a preset name becomes the table it stands for: { preset = name }, then the key is set
      lua_newtable(L);
      lua_insert(L, -2);
      lua.setField(-2, "preset");
      lua_pushvalue(L, -1);
      lua.setField(-3, keys[i].c_str());
    } else if (!lua_istable(L, -1)) {
      lua_settop(L, top);
      throw InputError(where + "'" + keys[i] + "' is not a table in the scenario");
    }
    lua_remove(L, -2);
  }
  // a number is a finite one: "inf" and "nan" stay words, as a script would write them ("inf"
  // is how map.overhang_clearance says off)
  char* end = nullptr;
  const double num = std::strtod(o.value.c_str(), &end);
  if (!o.value.empty() && end && *end == '\0' && std::isfinite(num)) {
    if (std::floor(num) == num && std::abs(num) < 9e15)
      lua_pushinteger(L, static_cast<lua_Integer>(num));
    else
      lua_pushnumber(L, num);
  } else if (o.value == "true" || o.value == "false") {
    lua_pushboolean(L, o.value == "true");
  } else {
    lua_pushlstring(L, o.value.data(), o.value.size());
  }
  lua.setField(-2, keys.back().c_str());
  lua_settop(L, top);
}

// A run's name names its folder (runs/<name>): one plain file name in UTF-8, so it can never
// reach outside runs/ or be unreadable in a report.
void checkRunName(TableReader& t, const std::string& name, bool given) {
  std::string why;
  if (name.empty() || name == "." || name == "..")
    why = "a non-empty file name other than . and ..";
  else if (name.size() > 128)
    why = "a name of at most 128 bytes";
  else if (name.find_first_of("/\\") != std::string::npos)
    why = "a plain file name (no / or \\: the name is the run folder under runs/)";
  else if (std::any_of(name.begin(), name.end(),
                       [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    why = "a name without control characters";
  else if (!engine::isValidUtf8(name))
    why = "a name in valid UTF-8";
  if (why.empty()) return;
  if (given) t.fail("name", why);
  throw InputError(t.lua().chunkName() + ": the scenario's name (from its file name) = \"" +
                   engine::printable(name) + "\": expected " + why + "; set name = \"...\"");
}

Scenario readScenario(std::unique_ptr<LuaState> lua, const fs::path& dir,
                      const std::vector<Override>& overrides, std::optional<uint64_t> seed) {
  lua_State* L = lua->L();
  if (!lua_istable(L, -1))
    throw InputError(lua->chunkName() + ": expected the script to return a scenario table, got " +
                     luaL_typename(L, -1));
  for (const Override& o : overrides) applyOverride(*lua, o);

  Scenario sc;
  ScenarioSpec& s = sc.spec;
  s.file = lua->chunkName();
  s.source = lua->sourceText();
  s.modules = lua->modules();
  TableReader t(*lua, -1, "scenario");
  s.name = fs::path(s.file).stem().string();
  const bool named = t.string("name", s.name);
  checkRunName(t, s.name, named);
  long long v = 0;
  if (t.integer("seed", v, 0, (1LL << 53))) s.seed = static_cast<uint64_t>(v);
  if (seed) s.seed = *seed;

  // terrain: a file name or a table
  if (t.type("terrain") == LUA_TSTRING) {
    t.string("terrain", s.terrain.file);
    s.terrain.file = (dir / s.terrain.file).lexically_normal().string();
  } else if (!withTable(t, "terrain", [&](TableReader& r) { readTerrain(r, s.terrain, dir); })) {
    t.fail("terrain", "a terrain file name or table (terrain is required)");
  }

  if (!withTable(t, "start", [&](TableReader& r) {
        const Eigen::Vector2d p = readXY(r);
        s.start = {p.x(), p.y(), 0.0};
        r.number("yaw", s.start.yaw, -10, 10, "rad");
      }))
    t.fail("start", "a table {x, y, yaw} (start is required)");

  if (t.has("goal") && t.has("goals"))
    t.fail("goals", "either goal or goals, not both (goals = {{x, y}, ...} lists them all)");
  withTable(t, "goal", [&](TableReader& r) { s.goals.push_back(readXY(r)); });
  if (t.pushTable("goals")) {
    const int n = static_cast<int>(lua_rawlen(L, -1));
    if (tableSize(L, -1) != n) {
      lua_pop(L, 1);
      t.fail("goals", "a list {{x = .., y = ..}, ...} with no holes and no named keys");
    }
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      TableReader g(*lua, -1, "scenario.goals[" + std::to_string(i) + "]");
      s.goals.push_back(readXY(g));
      g.finish();
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
  if (s.goals.empty())
    t.fail("goal", "a table {x, y} or a non-empty goals list (a goal is required)");
  t.number("goal_tolerance", s.goal_tolerance, 0.05, 100, "m");

  if (t.type("vehicle") == LUA_TSTRING) {
    std::string preset;
    t.string("vehicle", preset);
    s.vehicle = vehiclePreset(preset, t.where("vehicle") + "scenario.vehicle");
  } else if (t.pushTable("vehicle")) {
    TableReader r(*lua, -1, "scenario.vehicle");
    s.vehicle = readVehicle(r);
    lua_pop(L, 1);
  }
  readSensing(t, "scenario", s.lidar, s.map);
  if (t.pushTable("planner")) {
    TableReader r(*lua, -1, "scenario.planner");
    s.planner = readPlanner(r);
    lua_pop(L, 1);
  }
  s.planner.params.goal_tolerance = s.goal_tolerance;
  withTable(t, "limits", [&](TableReader& r) { readLimits(r, s.limits); });
  withTable(t, "render", [&](TableReader& r) { readRender(r, s.render); });
  t.number("tick_every_s", s.tick_every_s, 0.001, 1e6, "s");

  const int on_start = readCallback(t, "on_start");
  const int on_tick = readCallback(t, "on_tick");
  const int on_event = readCallback(t, "on_event");
  t.finish();
  lua_pop(L, 1);
  lua->seedRandom(s.seed);  // math.random in callbacks follows the run's seed
  sc.hooks = std::make_unique<LuaHooks>(*lua, on_start, on_tick, on_event);
  sc.lua = std::move(lua);
  return sc;
}

}  // namespace

Override parseOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + text + ": expected key.path=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides,
                      std::optional<uint64_t> seed) {
  // the seed is known only after reading the script; math.random is reseeded before callbacks
  auto lua = std::make_unique<LuaState>(seed.value_or(0));
  lua->runFile(path);
  Scenario sc = readScenario(std::move(lua), fs::path(path).parent_path(), overrides, seed);
  sc.terrain = buildTerrain(sc.spec);
  checkPoses(sc.spec, sc.terrain);
  return sc;
}

ScenarioSpec loadScenarioSpec(const std::string& path, const std::vector<Override>& overrides) {
  auto lua = std::make_unique<LuaState>();
  lua->runFile(path);
  return readScenario(std::move(lua), fs::path(path).parent_path(), overrides, std::nullopt).spec;
}

void readTerrainTable(TableReader& t, TerrainSpec& s, const std::string& dir) {
  readTerrain(t, s, fs::path(dir));
}

void readSensing(TableReader& t, const std::string& prefix, engine::LidarDef& lidar,
                 engine::ElevationMapDef& map) {
  if (t.type("lidar") == LUA_TSTRING) {
    std::string preset;
    t.choice("lidar", preset, {"vlp16", "os32"});
    lidar = preset == "os32" ? engine::os32() : engine::vlp16();
  } else {
    withTable(t, "lidar", [&](TableReader& r) { readLidar(r, lidar); });
  }
  engine::validate(lidar, t.where("lidar") + prefix + ".lidar");
  withTable(t, "map", [&](TableReader& r) { readMap(r, map); });
  engine::validate(map, t.where("map") + prefix + ".map");
}

Scenario loadScenarioString(const std::string& code, const std::string& name,
                            const std::string& dir, const std::vector<Override>& overrides,
                            std::optional<uint64_t> seed) {
  auto lua = std::make_unique<LuaState>(seed.value_or(0));
  lua->runString(code, name, dir);
  Scenario sc = readScenario(std::move(lua), dir, overrides, seed);
  sc.terrain = buildTerrain(sc.spec);
  checkPoses(sc.spec, sc.terrain);
  return sc;
}

Scenario readScenarioString(const std::string& code, const std::string& name,
                            const std::string& dir, long instruction_budget) {
  LuaLimits limits = LuaLimits::fromEnvironment();
  limits.instructions = instruction_budget;
  auto lua = std::make_unique<LuaState>(0, limits);
  lua->runString(code, name, dir);
  return readScenario(std::move(lua), dir, {}, std::nullopt);
}

}  // namespace hapsim::scenarios
