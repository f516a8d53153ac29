#include "scenarios/validate.h"

#include <lua.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <tuple>

#include "core/hash.h"
#include "core/input_error.h"
#include "core/stats.h"
#include "core/units.h"
#include "engine/rigs.h"
#include "engine/terrain_edit.h"
#include "engine/terrain_stats.h"
#include "engine/vehicle_sim.h"
#include "planner/feasibility.h"
#include "planner/follower.h"
#include "scenarios/json_io.h"
#include "scenarios/lua_state.h"
#include "scenarios/sensing.h"
#include "scenarios/table_reader.h"
#include "scenarios/vehicle_schema.h"

namespace hapsim::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// α for "no slope limit" when the check is asked for its numbers only (ratio; HapParams' range)
constexpr double kNoSlopeLimit = 100.0;
// default α grid (deg) and β grid
constexpr double kDefaultAlphaDeg[] = {10, 15, 20, 25, 30, 35, 40, 45};
constexpr double kDefaultBeta[] = {1.6, 2.4, 3.2, 4.8, 8.0};
// default candidate start points per edge asked for
constexpr long long kCandidatesPerEdge = 20;
// the drive's terrain is the edge's and its sensing poses' box grown by this much (m): the
// vehicle's half diagonal (0.6 m) plus room to slide before the slip bound ends the drive
constexpr double kPatchMargin = 2.0;
// arrived: the base is within the follower's stop distance of the edge end plus this (m)
constexpr double kArriveSlack = 0.05;
// the drive times out (stuck) after time_factor x the nominal time plus this (s)
constexpr double kStallGraceS = 1.0;
// the follower's period, as in the runner (s)
constexpr double kFollowerPeriod = 0.02;
// the rates' two-sided intervals
constexpr double kIntervalConfidence = 0.95;
// true heights are cast down from this far above the highest surface (m)
constexpr double kTruthRayHeadroom = 1.0;

// --- reading the script ------------------------------------------------------------------------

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

// --- edges -------------------------------------------------------------------------------------

planner::HapParams withThresholds(planner::HapParams p, double alpha, double beta) {
  p.slope_max = alpha;
  p.slope_sum_max = beta;
  return p;
}

const char* resultName(planner::EdgeResult r) {
  switch (r) {
    case planner::EdgeResult::ok:
      return "ok";
    case planner::EdgeResult::too_steep:
      return "too_steep";
    case planner::EdgeResult::too_bumpy:
      return "too_bumpy";
    case planner::EdgeResult::unknown:
      return "unknown";
    case planner::EdgeResult::outside:
      return "outside";
  }
  return "?";
}

// RMS of the strip's heights (centre line and the two side lines) off their least-squares plane
double stripRoughness(const planner::MapView& map, const Eigen::Vector2d& a,
                      const Eigen::Vector2d& b, const planner::HapParams& p, double half_width) {
  const double length = (b - a).norm();
  const int n = std::max(2, planner::metaSegmentsFor(length, p));
  const Eigen::Vector2d d = (b - a) / length, side(-d.y(), d.x());
  std::vector<Eigen::Vector3d> pts;
  for (double o : {-half_width, 0.0, half_width})
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(i) / n) + o * side;
      const double h = map.heightAt(q);
      if (!std::isnan(h)) pts.emplace_back(q.x() - a.x(), q.y() - a.y(), h);
    }
  if (pts.size() < 3) return NAN;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto& q : pts) {
    const Eigen::Vector3d row(1.0, q.x(), q.y());
    m += row * row.transpose();
    rhs += row * q.z();
  }
  const Eigen::Vector3d k = m.ldlt().solve(rhs);
  double ss = 0;
  for (const auto& q : pts) {
    const double r = q.z() - (k[0] + k[1] * q.x() + k[2] * q.y());
    ss += r * r;
  }
  return std::sqrt(ss / static_cast<double>(pts.size()));
}

// index of the bin [edges[i], edges[i+1]) holding x, or -1
int binOf(const std::vector<double>& edges, double x) {
  if (!(x >= edges.front()) || x >= edges.back()) return -1;
  const auto it = std::upper_bound(edges.begin(), edges.end(), x);
  return static_cast<int>(it - edges.begin()) - 1;
}

uint64_t trialSeed(uint64_t seed, int edge, int vehicle) {
  Fnv1a h;
  h.value(seed);
  h.value(edge);
  h.value(vehicle);
  return h.digest();
}

// nominal time (s) to drive `length` from rest at the follower's slowest slope speed
double nominalTime(double length, double speed, const planner::FollowerParams& f) {
  const double v = speed * f.slope_speed_min_ratio;
  const double ramp = v * v / (2 * f.max_accel);
  return length >= ramp ? length / v + v / (2 * f.max_accel) : std::sqrt(2 * length / f.max_accel);
}

DriveResult drive(const ValidateSpec& spec, const engine::Terrain& patch,
                  const engine::VehicleDef& vehicle, const PlannedEdge& e, double speed,
                  const planner::MapView& view) {
  DriveResult r;
  const double length = (e.b - e.a).norm();
  const Eigen::Vector2d d = (e.b - e.a) / length, n(-d.y(), d.x());
  const double slip_max = spec.slipMax(vehicle);
  const Eigen::Isometry3d base = engine::restingPose(patch, vehicle, {e.a.x(), e.a.y(), e.heading});
  engine::VehicleSim sim(patch, vehicle, base, engine::WorldDef{},
                         engine::TerrainCollisionOptions{}, spec.monitor);
  planner::FollowerParams fp = spec.planner.follower;
  fp.max_speed = std::min(speed, 10.0);
  planner::Follower follower(fp);
  follower.setTipGeometry(tipGeometry(vehicle));
  const std::vector<Eigen::Vector3d> path = {{e.a.x(), e.a.y(), 0.0}, {e.b.x(), e.b.y(), 0.0}};
  const double dt = sim.world().dt();
  const long settle_steps = std::lround(spec.settle_s / dt);
  const double limit = spec.time_factor * nominalTime(length, speed, fp) + kStallGraceS;

  // the outcome of the step just taken, or none while the drive goes on
  auto judge = [&]() -> std::optional<Outcome> {
    const engine::VehicleSample& s = sim.monitor().last();
    const Eigen::Vector2d q = s.position.head<2>() - e.a;
    const double cross = std::fabs(q.dot(n)), back = -q.dot(d);
    r.max_slip = std::max(r.max_slip, std::max(cross, back));
    if (const std::optional<Outcome> o = sim.monitor().outcome()) {
      // the monitor's outcomes: tipped, stuck, fell_off, physics_error
      r.reason = *o == Outcome::fell_off ? "fell off the terrain patch: " + sim.monitor().reason()
                                         : sim.monitor().reason();
      return o;
    }
    char why[128];
    if (cross > slip_max) {
      std::snprintf(why, sizeof why, "%.3f m off the edge's line > slip_max %.3f m", cross,
                    slip_max);
      r.reason = why;
      return Outcome::fell_off;
    }
    if (back > slip_max) {
      std::snprintf(why, sizeof why, "%.3f m back behind the edge start > slip_max %.3f m", back,
                    slip_max);
      r.reason = why;
      return Outcome::fell_off;
    }
    return std::nullopt;
  };

  std::optional<Outcome> outcome;
  sim.vehicle().brake();
  for (long i = 0; i < settle_steps && !outcome; ++i) {
    sim.step();
    outcome = judge();
  }
  const double t0 = sim.time();
  double next_follow = t0, arrived_at = -1;
  while (!outcome) {
    const double t = sim.time();
    if (arrived_at < 0 && t + 1e-9 >= next_follow) {
      const engine::VehicleSample& s = sim.monitor().last();
      const Eigen::Vector3d up = upInBody(sim.vehicle().basePose());
      const planner::Command c =
          follower.command(path, {s.position.head<2>(), s.yaw}, sim.vehicle().applied().v,
                           kFollowerPeriod, &view, &up);
      sim.vehicle().setCommand({c.v, c.omega});
      next_follow += kFollowerPeriod;
    }
    sim.step();
    outcome = judge();
    if (outcome) break;
    const double now = sim.time();
    const Eigen::Vector2d xy = sim.monitor().last().position.head<2>();
    if (arrived_at < 0 && (xy - e.b).norm() <= fp.stop_distance + kArriveSlack) {
      arrived_at = now;
      sim.vehicle().setCommand({0.0, 0.0});  // stop under the vehicle's own limits and hold
    }
    if (arrived_at >= 0 && now - arrived_at >= spec.hold_s - 1e-9) {
      outcome = Outcome::traversed;
      r.reason = "reached the edge end and stood";
    } else if (arrived_at < 0 && now - t0 > limit) {
      char why[128];
      std::snprintf(why, sizeof why, "%.2f m short of the edge end after %.1f s", (xy - e.b).norm(),
                    now - t0);
      outcome = Outcome::stuck;
      r.reason = why;
    }
  }
  r.outcome = *outcome;
  const engine::Monitor& m = sim.monitor();
  r.max_roll_deg = m.maxAbsRoll() * kRadToDeg;
  r.max_pitch_deg = m.maxAbsPitch() * kRadToDeg;
  r.max_abs_ltr = m.maxAbsLtr();
  r.time_s = sim.time() - t0;
  return r;
}

// --- statistics --------------------------------------------------------------------------------

// k / n, or null when n = 0
nlohmann::json ratio(long k, long n) {
  if (n <= 0) return nullptr;
  return static_cast<double>(k) / static_cast<double>(n);
}

nlohmann::json rateJson(long k, long n, double confidence) {
  const auto [lo, hi] = clopperPearson(k, n, confidence);
  return {{"rate", ratio(k, n)}, {"ci", {lo, hi}}};
}

// a drive's outcome read back from a chunk; anything else is an InputError naming `where`
Outcome driveOutcome(const std::string& name, const std::string& where) {
  Outcome o{};
  if (parse(name, o) && isDriveOutcome(o)) return o;
  std::string names = toString(Outcome::traversed);
  for (Outcome f : kDriveFailures) names += std::string(", ") + toString(f);
  throw InputError(where + ": outcome '" + name + "' is not one of " + names);
}

}  // namespace

// --- public ------------------------------------------------------------------------------------

bool isDriveOutcome(Outcome o) {
  return o == Outcome::traversed || std::find(std::begin(kDriveFailures), std::end(kDriveFailures),
                                              o) != std::end(kDriveFailures);
}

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

ValidationTerrain buildValidationTerrain(const ValidateSpec& spec, size_t index) {
  const ValidateTerrain& vt = spec.terrains.at(index);
  ScenarioSpec tmp;
  tmp.file = spec.file;
  tmp.terrain = vt.terrain;
  ValidationTerrain out;
  out.terrain = buildTerrain(tmp);
  engine::scaleHeights(out.terrain, vt.z_scale);
  out.caster = std::make_unique<engine::RayCaster>(out.terrain, 1);
  const engine::TerrainStats st = engine::terrainStats(out.terrain);
  out.min_xy = st.min_xy;
  out.max_xy = st.max_xy;
  // the true map: cast straight down at every cell centre from above everything
  const double res = spec.map.resolution;
  const int cols = std::max(1, static_cast<int>(std::ceil((st.max_xy.x() - st.min_xy.x()) / res)));
  const int rows = std::max(1, static_cast<int>(std::ceil((st.max_xy.y() - st.min_xy.y()) / res)));
  double top = st.z_max;
  for (const auto& b : out.caster->obstacleBoxes()) top = std::max(top, b.max().z());
  top += kTruthRayHeadroom;
  const float reach = static_cast<float>(top - st.z_min + 2 * kTruthRayHeadroom);
  out.truth = std::make_unique<planner::GridMap>(cols, rows, res, st.min_xy);
  const Eigen::Vector3f down(0, 0, -1);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      const Eigen::Vector2d c = out.truth->cellCenter(ix, iy);
      const Eigen::Vector3f o(static_cast<float>(c.x()), static_cast<float>(c.y()),
                              static_cast<float>(top));
      const engine::RayHit h = out.caster->cast(o, down, reach);
      out.truth->set(ix, iy,
                     h.target == engine::kNoTarget ? planner::GridMap::kUnknown
                                                   : static_cast<float>(top - h.range));
    }
  return out;
}

EdgePlan planEdges(const ValidateSpec& spec,
                   const std::vector<const ValidationTerrain*>& terrains) {
  const int n_slope = static_cast<int>(spec.slope_bins_deg.size()) - 1;
  const int n_rough = static_cast<int>(spec.roughness_bins.size()) - 1;
  std::vector<std::vector<PlannedEdge>> strata(static_cast<size_t>(n_slope * n_rough));
  const planner::HapParams open = withThresholds(spec.planner.params, kNoSlopeLimit, kInf);
  const double half_width = spec.planner.params.footprint_half_width > 0
                                ? spec.planner.params.footprint_half_width
                                : 0.5 * spec.vehicles.front().width;
  const double behind = spec.sense_from;
  // a start closer than the vehicle's half diagonal to an obstacle's box would spawn it inside
  double clearance = 0;
  for (const engine::VehicleDef& v : spec.vehicles)
    clearance = std::max(clearance, 0.5 * std::hypot(v.length, v.width));
  planner::Rng rng(spec.seed);
  EdgePlan plan;
  for (long long c = 0; c < spec.candidates; ++c) {
    const int ti = static_cast<int>(c % static_cast<long long>(terrains.size()));
    const ValidationTerrain& vt = *terrains[static_cast<size_t>(ti)];
    const Eigen::Vector2d lo = vt.min_xy + Eigen::Vector2d::Constant(spec.margin);
    const Eigen::Vector2d hi = vt.max_xy - Eigen::Vector2d::Constant(spec.margin);
    // the draws happen whether or not the terrain has room, so the sequence is fixed
    const double ux = rng.uniform(), uy = rng.uniform(), u0 = rng.uniform();
    ++plan.candidates_drawn;
    if (!(lo.x() < hi.x() && lo.y() < hi.y())) continue;
    const Eigen::Vector2d a(lo.x() + ux * (hi.x() - lo.x()), lo.y() + uy * (hi.y() - lo.y()));
    const Eigen::AlignedBox2d inner(lo, hi);
    bool blocked = false;
    for (const Eigen::AlignedBox3d& ob : vt.caster->obstacleBoxes())
      blocked = blocked ||
                Eigen::AlignedBox2d(ob.min().head<2>(), ob.max().head<2>()).exteriorDistance(a) <
                    clearance;
    if (blocked) continue;
    for (int k = 0; k < spec.headings; ++k) {
      const double heading =
          std::fmod(2 * M_PI * (u0 + static_cast<double>(k) / spec.headings), 2 * M_PI);
      const Eigen::Vector2d d(std::cos(heading), std::sin(heading));
      const Eigen::Vector2d b = a + spec.length * d;
      if (!inner.contains(b) || !inner.contains(Eigen::Vector2d(a - behind * d))) continue;
      const planner::EdgeCheck chk = planner::checkEdge(*vt.truth, a, b, open);
      if (!chk.ok()) continue;  // not all known: off the ground or over a hole
      PlannedEdge e;
      e.terrain = ti;
      e.a = a;
      e.b = b;
      e.heading = heading;
      e.true_max_slope = chk.max_slope;
      e.true_slope_sum = chk.slope_sum;
      e.roughness = stripRoughness(*vt.truth, a, b, open, half_width);
      e.slope_bin = binOf(spec.slope_bins_deg, std::atan(e.true_max_slope) * kRadToDeg);
      e.roughness_bin = binOf(spec.roughness_bins, e.roughness);
      if (e.slope_bin < 0 || e.roughness_bin < 0) continue;
      strata[static_cast<size_t>(e.slope_bin * n_rough + e.roughness_bin)].push_back(e);
    }
  }
  // one per stratum in turn, in draw order within each
  std::vector<PlannedEdge> picked;
  for (size_t round = 0; static_cast<int>(picked.size()) < spec.count; ++round) {
    bool any = false;
    for (const auto& s : strata) {
      if (round >= s.size()) continue;
      any = true;
      picked.push_back(s[round]);
      if (static_cast<int>(picked.size()) == spec.count) break;
    }
    if (!any) break;
  }
  // grouped by terrain (a worker then loads few terrains), pick order kept within
  std::stable_sort(picked.begin(), picked.end(), [](const PlannedEdge& x, const PlannedEdge& y) {
    return x.terrain < y.terrain;
  });
  for (size_t i = 0; i < picked.size(); ++i) picked[i].id = static_cast<int>(i);
  plan.edges = std::move(picked);
  for (const auto& s : strata) plan.stratum_candidates.push_back(static_cast<int>(s.size()));
  return plan;
}

nlohmann::json toJson(const EdgePlan& plan, const ValidateSpec& spec) {
  nlohmann::json edges = nlohmann::json::array();
  for (const PlannedEdge& e : plan.edges)
    edges.push_back({{"id", e.id},
                     {"terrain", e.terrain},
                     {"ax", e.a.x()},
                     {"ay", e.a.y()},
                     {"bx", e.b.x()},
                     {"by", e.b.y()},
                     {"heading", e.heading},
                     {"true_max_slope", e.true_max_slope},
                     {"true_slope_sum", e.true_slope_sum},
                     {"roughness", e.roughness},
                     {"slope_bin", e.slope_bin},
                     {"roughness_bin", e.roughness_bin}});
  return {{"script_hash", spec.hash()},
          {"candidates_drawn", plan.candidates_drawn},
          {"stratum_candidates", plan.stratum_candidates},
          {"edges", edges}};
}

EdgePlan edgePlanFromJson(const nlohmann::json& j) {
  EdgePlan p;
  p.candidates_drawn = j.at("candidates_drawn").get<long long>();
  p.stratum_candidates = j.at("stratum_candidates").get<std::vector<int>>();
  for (const auto& e : j.at("edges")) {
    PlannedEdge x;
    x.id = e.at("id").get<int>();
    x.terrain = e.at("terrain").get<int>();
    x.a = {e.at("ax").get<double>(), e.at("ay").get<double>()};
    x.b = {e.at("bx").get<double>(), e.at("by").get<double>()};
    x.heading = e.at("heading").get<double>();
    x.true_max_slope = e.at("true_max_slope").get<double>();
    x.true_slope_sum = e.at("true_slope_sum").get<double>();
    x.roughness = e.at("roughness").get<double>();
    x.slope_bin = e.at("slope_bin").get<int>();
    x.roughness_bin = e.at("roughness_bin").get<int>();
    p.edges.push_back(x);
  }
  return p;
}

Outcome EdgeTrial::outcome() const {
  for (Outcome worst : kDriveFailures)
    for (const DriveResult& d : drives)
      if (d.outcome == worst) return worst;
  return Outcome::traversed;
}

nlohmann::json toJson(const EdgeTrial& t) {
  nlohmann::json drives = nlohmann::json::array();
  for (const DriveResult& d : t.drives)
    drives.push_back({{"outcome", toString(d.outcome)},
                      {"reason", d.reason},
                      {"max_roll_deg", d.max_roll_deg},
                      {"max_pitch_deg", d.max_pitch_deg},
                      {"max_abs_ltr", d.max_abs_ltr},
                      {"max_slip", d.max_slip},
                      {"time_s", d.time_s}});
  return {{"edge", t.edge},
          {"vehicle", t.vehicle},
          {"sensed_max_slope", t.sensed_max_slope},
          {"sensed_slope_sum", t.sensed_slope_sum},
          {"sensed_result", t.sensed_result},
          {"accept_sensed", t.accept_sensed},
          {"accept_true", t.accept_true},
          {"drives", drives}};
}

EdgeTrial edgeTrialFromJson(const nlohmann::json& j) {
  EdgeTrial t;
  t.edge = j.at("edge").get<int>();
  t.vehicle = j.at("vehicle").get<int>();
  t.sensed_max_slope = j.at("sensed_max_slope").get<double>();
  t.sensed_slope_sum = j.at("sensed_slope_sum").get<double>();
  t.sensed_result = j.at("sensed_result").get<std::string>();
  t.accept_sensed = j.at("accept_sensed").get<std::string>();
  t.accept_true = j.at("accept_true").get<std::string>();
  for (const auto& d : j.at("drives")) {
    DriveResult r;
    r.outcome =
        driveOutcome(d.at("outcome").get<std::string>(),
                     "edge " + std::to_string(t.edge) + ", vehicle " + std::to_string(t.vehicle) +
                         ", drive " + std::to_string(t.drives.size() + 1));
    r.reason = d.at("reason").get<std::string>();
    r.max_roll_deg = d.at("max_roll_deg").get<double>();
    r.max_pitch_deg = d.at("max_pitch_deg").get<double>();
    r.max_abs_ltr = d.at("max_abs_ltr").get<double>();
    r.max_slip = d.at("max_slip").get<double>();
    r.time_s = d.at("time_s").get<double>();
    t.drives.push_back(r);
  }
  return t;
}

EdgeTrial runEdgeTrial(const ValidateSpec& spec, const ValidationTerrain& terrain,
                       const PlannedEdge& e, int vehicle) {
  const engine::VehicleDef& veh = spec.vehicles.at(static_cast<size_t>(vehicle));
  EdgeTrial t;
  t.edge = e.id;
  t.vehicle = vehicle;
  const Eigen::Vector2d d = (e.b - e.a).normalized();
  const double behind = spec.sense_from;
  // the patch the sensing poses and the drive stand on (groundHeight on it is cheap)
  Eigen::AlignedBox2d box;
  box.extend(e.a);
  box.extend(e.b);
  box.extend(Eigen::Vector2d(e.a - behind * d));
  box.min() -= Eigen::Vector2d::Constant(kPatchMargin);
  box.max() += Eigen::Vector2d::Constant(kPatchMargin);
  const engine::Terrain patch = engine::cropTerrain(terrain.terrain, box);

  // the planner's view after the scans on the way to the edge start
  planner::Rng rng(trialSeed(spec.seed, e.id, vehicle));
  const std::vector<double> poses = spec.senseDistances();
  Sensing sensing(spec.lidar, spec.map, veh, terrainFence(terrain.terrain), e.a - poses[0] * d);
  planner::GridMap view(1, 1, 1.0, {0, 0});
  for (double s : poses) {
    const Eigen::Vector2d p = e.a - s * d;
    sensing.sense(*terrain.caster, engine::restingPose(patch, veh, {p.x(), p.y(), e.heading}), &rng,
                  view);
  }

  // the same check the planner makes, at every (α, β), on the view and on the true map
  const planner::EdgeCheck open =
      planner::checkEdge(view, e.a, e.b, withThresholds(spec.planner.params, kNoSlopeLimit, kInf));
  t.sensed_max_slope = open.max_slope;
  t.sensed_slope_sum = open.slope_sum;
  t.sensed_result = resultName(open.result);
  for (double alpha : spec.slope_max)
    for (double beta : spec.slope_sum_max) {
      const planner::HapParams p = withThresholds(spec.planner.params, alpha, beta);
      t.accept_sensed += planner::checkEdge(view, e.a, e.b, p).ok() ? '1' : '0';
      t.accept_true += planner::checkEdge(*terrain.truth, e.a, e.b, p).ok() ? '1' : '0';
    }

  for (double speed : spec.speeds) t.drives.push_back(drive(spec, patch, veh, e, speed, view));
  return t;
}

nlohmann::json rigsJson(const ValidateSpec& spec, int vehicle) {
  const engine::VehicleDef& v = spec.vehicles.at(static_cast<size_t>(vehicle));
  if (!spec.rigs) return {{"vehicle", v.name}, {"skipped", true}};
  double ground_mu = kInf;
  for (const ValidateTerrain& t : spec.terrains)
    ground_mu = std::min(ground_mu, t.terrain.friction);
  const engine::VehicleStatics st = engine::computeStatics(v);
  const engine::TiltResult lat = engine::tiltLateral(v);
  const engine::TiltResult pitch = engine::tiltPitch(v);
  engine::InclineDef incline;
  incline.ground_friction = ground_mu;
  const double climb = engine::maxClimbDeg(v, v.wheel_friction, incline);
  const double mu = v.wheel_friction * ground_mu;
  const double traction = std::atan(mu) * kRadToDeg;
  const double tip = lat.tipped ? lat.tip_deg : st.tip_deg;
  const double pitch_over = pitch.tipped ? pitch.tip_deg : st.pitch_over_deg;
  const double limit = std::min({tip, pitch_over, climb, traction, st.torque_climb_deg});
  return {{"vehicle", v.name},
          {"tip_deg", lat.tip_deg},
          {"tip_lift_deg", lat.lift_deg},
          {"tip_analytic_deg", st.tip_deg},
          {"pitch_over_deg", pitch.tip_deg},
          {"pitch_over_analytic_deg", st.pitch_over_deg},
          {"climb_deg", climb},
          {"mu", mu},
          {"traction_deg", traction},
          {"torque_climb_deg", st.torque_climb_deg},
          {"limit_deg", limit}};
}

nlohmann::json summarize(const ValidateSpec& spec, const std::vector<EdgeTrial>& trials,
                         int vehicle, const nlohmann::json& rigs) {
  std::vector<const EdgeTrial*> mine;
  for (const EdgeTrial& t : trials)
    if (t.vehicle == vehicle) mine.push_back(&t);
  long failed_total = 0, traversable_total = 0;
  std::map<std::string, long> outcomes;  // by name: the JSON object's order
  for (const EdgeTrial* t : mine) {
    const Outcome o = t->outcome();
    ++outcomes[toString(o)];
    (o == Outcome::traversed ? traversable_total : failed_total) += 1;
  }
  const size_t nb = spec.slope_sum_max.size();
  nlohmann::json cells = nlohmann::json::array();
  // sensed-map failures per cell, for the recommendation
  struct Cell {
    double alpha, beta;
    long accepted, failures;
    double upper;
  };
  std::vector<Cell> sensed;
  for (size_t i = 0; i < spec.slope_max.size(); ++i)
    for (size_t j = 0; j < nb; ++j) {
      const size_t bit = i * nb + j;
      nlohmann::json cell = {{"slope_max", spec.slope_max[i]},
                             {"slope_max_deg", std::atan(spec.slope_max[i]) * kRadToDeg},
                             {"slope_sum_max", spec.slope_sum_max[j]}};
      for (const char* which : {"sensed", "true"}) {
        const bool use_sensed = which[0] == 's';
        long accepted = 0, failures = 0, rejected_traversable = 0;
        std::map<std::string, long> kinds;
        for (Outcome o : kDriveFailures) kinds[toString(o)] = 0;
        for (const EdgeTrial* t : mine) {
          const std::string& bits = use_sensed ? t->accept_sensed : t->accept_true;
          const bool acc = bit < bits.size() && bits[bit] == '1';
          const Outcome o = t->outcome();
          if (acc) {
            ++accepted;
            if (o != Outcome::traversed) ++failures, ++kinds[toString(o)];
          } else if (o == Outcome::traversed) {
            ++rejected_traversable;
          }
        }
        const double upper = clopperPearsonUpper(failures, accepted, spec.confidence);
        nlohmann::json m = {{"accepted", accepted},
                            {"failures", failures},
                            {"failures_by_outcome", kinds},
                            {"rejected_traversable", rejected_traversable},
                            {"false_accept", rateJson(failures, accepted, kIntervalConfidence)},
                            {"false_accept_upper", upper},
                            {"false_reject", rateJson(rejected_traversable, traversable_total,
                                                      kIntervalConfidence)},
                            {"failed_accepted_fraction", ratio(failures, failed_total)},
                            {"traversable_accepted_fraction",
                             ratio(traversable_total - rejected_traversable, traversable_total)}};
        cell[which] = m;
        if (use_sensed)
          sensed.push_back({spec.slope_max[i], spec.slope_sum_max[j], accepted, failures, upper});
      }
      cells.push_back(cell);
    }
  // the recommendation: among the cells with no observed failure, a one-sided bound within
  // max_false_accept and α below the rigs' limit, the one that accepts the most edges (the least
  // conservative safe pair: acceptance grows with α and β, so "largest" is taken in that order),
  // ties to the larger α, then the larger β
  const double limit_deg = rigs.value("limit_deg", 90.0);
  const Cell* best = nullptr;
  bool capped = false;
  for (const Cell& c : sensed) {
    if (c.failures != 0 || c.upper > spec.max_false_accept) continue;
    if (std::atan(c.alpha) * kRadToDeg >= limit_deg) {
      capped = true;
      continue;
    }
    if (!best ||
        std::tie(c.accepted, c.alpha, c.beta) > std::tie(best->accepted, best->alpha, best->beta))
      best = &c;
  }
  // per β the largest safe α: the frontier the recommendation was picked from
  nlohmann::json frontier = nlohmann::json::array();
  for (size_t j = 0; j < nb; ++j) {
    const Cell* top = nullptr;
    for (size_t i = 0; i < spec.slope_max.size(); ++i) {
      // failures only grow with α; a bound too loose at small α may tighten further on
      const Cell& c = sensed[i * nb + j];
      if (c.failures != 0 || std::atan(c.alpha) * kRadToDeg >= limit_deg) break;
      if (c.upper <= spec.max_false_accept) top = &c;
    }
    frontier.push_back(
        {{"slope_sum_max", spec.slope_sum_max[j]},
         {"slope_max_deg",
          top ? nlohmann::json(std::atan(top->alpha) * kRadToDeg) : nlohmann::json(nullptr)},
         {"accepted_edges", top ? nlohmann::json(top->accepted) : nlohmann::json(nullptr)}});
  }
  nlohmann::json rec = {{"found", best != nullptr},
                        {"confidence", spec.confidence},
                        {"max_false_accept", spec.max_false_accept},
                        {"limit_deg", limit_deg},
                        {"capped_by_rigs", capped},
                        {"frontier", frontier}};
  if (best) {
    rec["slope_max"] = best->alpha;
    rec["slope_max_deg"] = std::atan(best->alpha) * kRadToDeg;
    rec["slope_sum_max"] = best->beta;
    rec["accepted_edges"] = best->accepted;
    rec["failures"] = best->failures;
    rec["false_accept_upper"] = best->upper;
    rec["below_limits"] = std::atan(best->alpha) * kRadToDeg < limit_deg;
    // the smallest α of the grid at this β where a failure was accepted: the margin's other side
    nlohmann::json first_fail = nullptr;
    for (const Cell& c : sensed)
      if (c.beta == best->beta && c.failures > 0) {
        first_fail = {{"slope_max", c.alpha},
                      {"slope_max_deg", std::atan(c.alpha) * kRadToDeg},
                      {"accepted", c.accepted},
                      {"failures", c.failures}};
        break;
      }
    rec["first_failing"] = first_fail;
  } else {
    for (const char* k : {"slope_max", "slope_max_deg", "slope_sum_max", "accepted_edges",
                          "failures", "false_accept_upper", "below_limits", "first_failing"})
      rec[k] = nullptr;
  }
  nlohmann::json alpha_deg = nlohmann::json::array();
  for (double a : spec.slope_max) alpha_deg.push_back(std::atan(a) * kRadToDeg);
  return {{"vehicle", spec.vehicles.at(static_cast<size_t>(vehicle)).name},
          {"edges", mine.size()},
          {"outcomes", outcomes},
          {"grid",
           {{"slope_max", spec.slope_max},
            {"slope_max_deg", alpha_deg},
            {"slope_sum_max", spec.slope_sum_max},
            {"order", "slope_max-major: cells[i * len(slope_sum_max) + j]"},
            {"cells", cells}}},
          {"recommended", rec},
          {"rigs", rigs}};
}

std::string edgesCsv(const ValidateSpec& spec, const EdgePlan& plan,
                     const std::vector<EdgeTrial>& trials) {
  std::string out =
      "edge,terrain,vehicle,speed,ax,ay,bx,by,heading_deg,slope_bin,roughness_bin,"
      "true_max_slope_deg,true_slope_sum,roughness_m,sensed_result,sensed_max_slope_deg,"
      "sensed_slope_sum,outcome,edge_outcome,max_roll_deg,max_pitch_deg,max_abs_ltr,max_slip_m,"
      "time_s,accept_sensed,accept_true,reason\n";
  char row[512];
  for (const EdgeTrial& t : trials) {
    const PlannedEdge& e = plan.edges.at(static_cast<size_t>(t.edge));
    for (size_t s = 0; s < t.drives.size(); ++s) {
      const DriveResult& d = t.drives[s];
      std::string reason = d.reason;
      std::replace(reason.begin(), reason.end(), ',', ';');
      std::replace(reason.begin(), reason.end(), '"', '\'');
      std::snprintf(
          row, sizeof row,
          "%d,%s,%s,%.3f,%.4f,%.4f,%.4f,%.4f,%.2f,%d,%d,%.3f,%.4f,%.5f,%s,%.3f,%.4f,%s,%s,%.2f,"
          "%.2f,%.3f,%.4f,%.3f,",
          e.id, spec.terrains.at(static_cast<size_t>(e.terrain)).name.c_str(),
          spec.vehicles.at(static_cast<size_t>(t.vehicle)).name.c_str(), spec.speeds.at(s), e.a.x(),
          e.a.y(), e.b.x(), e.b.y(), e.heading * kRadToDeg, e.slope_bin, e.roughness_bin,
          std::atan(e.true_max_slope) * kRadToDeg, e.true_slope_sum, e.roughness,
          t.sensed_result.c_str(), std::atan(t.sensed_max_slope) * kRadToDeg, t.sensed_slope_sum,
          toString(d.outcome), toString(t.outcome()), d.max_roll_deg, d.max_pitch_deg,
          d.max_abs_ltr, d.max_slip, d.time_s);
      out += row;
      out += t.accept_sensed;
      out += ',';
      out += t.accept_true;
      out += ',';
      out += reason;
      out += '\n';
    }
  }
  return out;
}

}  // namespace hapsim::scenarios
