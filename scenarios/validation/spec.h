#pragma once
// A validation script (docs/validate.md, docs/lua-api.md "Validation scripts") as a plain struct,
// read through TableReader: unknown keys, wrong types and bad ranges are InputErrors at file:line.
//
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
//
// The validation's other parts: the true terrains (validation/terrain.h), the stratified sample
// (validation/edge_plan.h), the trials (validation/trial.h), their files (validation/codec.h), the
// rates (validation/stats.h) and the summary with the recommendation (validation/summary.h).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/monitor.h"
#include "engine/vehicle_def.h"
#include "planner/params.h"
#include "scenarios/drive_session.h"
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
  // the blind zone is filled only where no earlier approach pose had the cell in view, as in
  // the closed loop (map.blind_fill_start_only); false: round every approach pose (the view is
  // frozen at the last pose, and a driving robot would see the ground about the start come in)
  bool sense_blind_fill_start_only = false;

  // --- the (α, β) grid ---
  std::vector<double> slope_max;      // α values (ratios), ascending
  std::vector<double> slope_sum_max;  // β values, ascending

  // --- the drive ---
  // braked at the start before driving (s); a run's settle (scenarios/drive_session.h)
  double settle_s = kSettleS;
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

/// α for "no slope limit", when the check is asked for its numbers only (a ratio: the top of
/// HapParams' range).
inline constexpr double kNoSlopeLimit = 100.0;

/// `p` with the grid cell's thresholds: slope_max = alpha, slope_sum_max = beta.
inline planner::HapParams withThresholds(planner::HapParams p, double alpha, double beta) {
  p.slope_max = alpha;
  p.slope_sum_max = beta;
  return p;
}

}  // namespace hapsim::scenarios
