#pragma once
// α/β validation (DESIGN §7 step 2, docs/validate.md): does the planner's feasibility check keep
// the real vehicle upright?
//
// A validation script returns a table:
//   return {
//     name = "validate_default", seed = 1,
//     vehicle = "scout2",                 -- or vehicles = { "scout2", { preset = ..., ... } }
//     lidar = "vlp16", map = { resolution = 0.1 }, planner = { footprint_half_width = 0.5 },
//     terrains = {                        -- the scenario schema's terrain tables, plus
//     name/z_scale
//       { name = "hills", file = "../assets/terrain/hills.ply" },
//       { name = "steep", generate = { kind = "hills", seed = 7 }, z_scale = 2.5 },
//     },
//     edges = { count = 600, length = 0.5, headings = 4, speeds = { 0.5, 1.0 },
//               slope_bins_deg = { 0, 5, 10, ... }, roughness_bins = { 0, 0.01, 0.03 } },
//     sense = { from = 4, to = 1, step = 0.25 },
//     grid = { slope_max_deg = { 10, 15, ... }, slope_sum_max = { 1.6, 2.4, ... } },
//     drive = { slip_max = 0.15 }, confidence = 0.95, max_false_accept = 0.01,
//     closed_loop = { "demo.lua", "hills.lua" },
//   }
// docs/lua-api.md lists every key.
//
// The work splits into a plan (the stratified edge sample, made once, written to plan.json), the
// edge trials (sensing, the feasibility check over the grid, the physical drive; any subset in
// any process gives the same answer per edge) and the summary (rates, intervals, the
// recommendation), so the CLI can run trials in parallel processes and resume.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/outcome.h"
#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/ray_caster.h"
#include "engine/terrain.h"
#include "engine/vehicle_def.h"
#include "planner/grid_map.h"
#include "scenarios/planner_schema.h"
#include "scenarios/scenario.h"

namespace hapsim::scenarios {

/// One terrain of a validation: the scenario schema's terrain, a name and a vertical exaggeration.
struct ValidateTerrain {
  std::string name;
  TerrainSpec terrain;
  double z_scale = 1.0;  // ground and obstacle heights scaled about the lowest ground point
};

/// A validation script as a plain struct.
struct ValidateSpec {
  std::string name;
  std::string file;    // the script
  std::string source;  // its text (hashed into plan.json so a resume never mixes scripts)
  std::vector<LuaModule> modules;  // the lib/ modules it required (hashed with it)
  uint64_t seed = 1;
  std::vector<engine::VehicleDef> vehicles{engine::defaultScout2()};
  engine::LidarDef lidar = engine::vlp16();
  engine::ElevationMapDef map;
  PlannerSpec planner;  // everything but α and β (footprint, meta-segments, follower, ...)
  std::vector<ValidateTerrain> terrains;

  // --- edges ---
  int count = 300;                       // directed edges in the sample
  double length = 0.5;                   // edge length (m); default: planner.step
  int headings = 4;                      // edges per drawn start point, evenly spaced headings
  std::vector<double> speeds{0.5, 1.0};  // follower max_speed per drive (m/s)
  std::vector<double> slope_bins_deg{0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 60};
  std::vector<double> roughness_bins{0, 0.01, 0.03, 0.1};  // RMS off the strip's plane (m)
  long long candidates = 0;  // start points drawn to fill the strata from (0: 20 x count)
  double margin = 2.0;       // edges and sensing poses keep this far inside the extent (m)

  // --- sensing: the approach, a scan every `step` m from `from` m to `to` m behind the start ---
  double sense_from = 4.0, sense_to = 1.0, sense_step = 0.25;

  // --- the (α, β) grid ---
  std::vector<double> slope_max;      // α values (ratios), ascending
  std::vector<double> slope_sum_max;  // β values, ascending

  // --- the drive ---
  double settle_s = 0.5;   // braked at the start before driving (s), as the runner does
  double slip_max = -1;    // fell_off: off the edge's line by more than this (m); < 0: the
                           // footprint strip's margin, planner.footprint_half_width - width / 2
  double hold_s = 1.0;     // after arriving, stopped this long, still watched (s)
  double time_factor = 2;  // stuck: not arrived after time_factor x the nominal time
  engine::MonitorDef monitor;

  // --- the recommendation ---
  double confidence = 0.95;        // for the one-sided bound on the false-accept rate
  double max_false_accept = 0.01;  // the bound must be at most this (0 failures: n >= 299)

  std::vector<std::string> closed_loop;  // scenario scripts run at the recommendation
  bool rigs = true;  // run the tilt and incline rigs (off: no rig limit on the recommendation)

  /// The sensing poses' distances behind the edge start (m), from `from` down to `to`.
  std::vector<double> senseDistances() const;
  /// The slip bound for `vehicle` (m).
  double slipMax(const engine::VehicleDef& vehicle) const;
  /// FNV-1a of the script text, the modules it required and the seed, hex.
  std::string hash() const;
};

/// Loads a validation script; throws InputError("file:line: ...") on bad input (unknown keys,
/// wrong types, missing terrain files, ...).
ValidateSpec loadValidateSpec(const std::string& path);
/// The same from a string (tests); relative paths from `dir`.
ValidateSpec loadValidateSpecString(const std::string& code, const std::string& name,
                                    const std::string& dir);

/// A terrain loaded for validation: the terrain, its ray caster and the true height map.
struct ValidationTerrain {
  engine::Terrain terrain;
  std::unique_ptr<engine::RayCaster> caster;
  /// The true terrain as a MapView: the highest surface (ground or obstacle) at every cell centre,
  /// over the whole extent, at the elevation map's resolution.
  std::unique_ptr<planner::GridMap> truth;
  Eigen::Vector2d min_xy{0, 0}, max_xy{0, 0};
};

/// Builds terrain `index` of the spec (load or generate, obstacles, z_scale, caster, truth).
ValidationTerrain buildValidationTerrain(const ValidateSpec& spec, size_t index);

/// One directed edge of the sample.
struct PlannedEdge {
  int id = 0;       // 0-based, the order of plan.json
  int terrain = 0;  // index into spec.terrains
  Eigen::Vector2d a{0, 0}, b{0, 0};
  double heading = 0;         // rad
  double true_max_slope = 0;  // ratio, checkEdge on the true map (strip lines and cross slope)
  double true_slope_sum = 0;  // Σℓ, likewise
  double roughness = 0;       // RMS of the strip's true heights off their plane (m)
  int slope_bin = 0, roughness_bin = 0;
};

/// The stratified sample: candidates drawn (seeded) on the terrains in turn, binned by true max
/// slope x roughness, then taken one per stratum in turn until spec.count edges.
struct EdgePlan {
  std::vector<PlannedEdge> edges;
  long long candidates_drawn = 0;
  std::vector<int> stratum_candidates;  // candidates per stratum (slope-major)
};

/// Draws the plan; `terrains[i]` is spec.terrains[i] built.
EdgePlan planEdges(const ValidateSpec& spec, const std::vector<const ValidationTerrain*>& terrains);

nlohmann::json toJson(const EdgePlan& plan, const ValidateSpec& spec);
EdgePlan edgePlanFromJson(const nlohmann::json& j);

/// How a drive can fail, worst first: the order EdgeTrial::outcome() picks in.
inline constexpr Outcome kDriveFailures[] = {Outcome::tipped, Outcome::fell_off, Outcome::stuck,
                                             Outcome::physics_error};
/// traversed or one of kDriveFailures.
bool isDriveOutcome(Outcome o);

/// What one drive did.
struct DriveResult {
  Outcome outcome = Outcome::traversed;  // traversed, tipped, fell_off, stuck or physics_error
  std::string reason;
  double max_roll_deg = 0, max_pitch_deg = 0, max_abs_ltr = 0;
  double max_slip = 0;  // largest distance off the edge's line (m)
  double time_s = 0;    // from the end of the settle to the end of the drive (s)
  bool failed() const { return outcome != Outcome::traversed; }
};

/// One edge tried by one vehicle: decisions over the grid on the sensed and the true map, and a
/// drive per speed.
struct EdgeTrial {
  int edge = 0;
  int vehicle = 0;
  double sensed_max_slope = 0, sensed_slope_sum = 0;  // checkEdge with α, β off
  std::string sensed_result;                          // its EdgeResult: ok, unknown, outside, ...
  std::string accept_sensed, accept_true;  // '1'/'0' per grid cell, α-major (α0β0, α0β1, ...)
  std::vector<DriveResult> drives;         // one per spec.speeds
  /// The worst drive's outcome (traversed only if every speed traversed): tipped, then fell_off,
  /// stuck, physics_error.
  Outcome outcome() const;
};

nlohmann::json toJson(const EdgeTrial& t);
/// Throws InputError naming the edge and the value for an outcome that is not a drive's.
EdgeTrial edgeTrialFromJson(const nlohmann::json& j);

/// Runs one edge for one vehicle on its (built) terrain. Deterministic: the same spec and edge
/// give the same trial in any process, whatever ran before.
EdgeTrial runEdgeTrial(const ValidateSpec& spec, const ValidationTerrain& terrain,
                       const PlannedEdge& edge, int vehicle);

/// Rig results for a vehicle (hapsim tilt) and the friction of the validation's terrains;
/// {"skipped": true} when spec.rigs is off.
nlohmann::json rigsJson(const ValidateSpec& spec, int vehicle);

/// The summary for one vehicle: per grid cell and map (sensed, true) the counts, the
/// false-accept rate (failures among accepted edges) and false-reject rate (rejected among
/// traversable edges) with Clopper-Pearson intervals, and the recommendation. `rigs` is
/// rigsJson()'s object; the recommended α must lie below its limit_deg.
nlohmann::json summarize(const ValidateSpec& spec, const std::vector<EdgeTrial>& trials,
                         int vehicle, const nlohmann::json& rigs);

/// edges.csv: one row per edge x vehicle x speed.
std::string edgesCsv(const ValidateSpec& spec, const EdgePlan& plan,
                     const std::vector<EdgeTrial>& trials);

}  // namespace hapsim::scenarios
