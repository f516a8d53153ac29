#pragma once
// The closed-loop runner: physics, sensing and the planner in lockstep on simulated time
// (docs/lua-api.md, "The run loop").
//
//   every physics step (1/240 s): vehicle motors <- command, Bullet step, monitor
//   every sensor period (1/lidar.rate_hz, 0.1 s): LiDAR scan -> elevation map (moved with the
//   robot) every planner period (0.1 s): Planner::tick(map, pose, goal, budget, rng) -> plan
//   (the planner named by planner.name, planner/registry.h) every follower period (0.02 s):
//   Follower::command(plan.path, pose) -> (v, omega)
//
// The physical part (the settle, the physics steps, the follower's period) is a DriveSession
// (scenarios/drive_session.h), the same one validation drives with.
//
// Before the loop the true terrain is sampled at the map's resolution (scenarios/truth_grid.h)
// for oracle_length_m and, only when the planner is the oracle, for the planner.
//
// One seeded Rng per run (the scenario's seed) is passed to everything that draws
// random numbers, in a fixed order, so the same seed gives the same trajectory_hash.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/draw_list.h"
#include "core/outcome.h"
#include "engine/elevation_map.h"
#include "engine/vehicle_sim.h"
#include "planner/hap.h"
#include "planner/planner.h"
#include "scenarios/drive_session.h"
#include "scenarios/planner_trace.h"
#include "scenarios/scenario.h"

namespace hapsim::scenarios {

/// Fixed rates of the loop (s).
struct LoopRates {
  double planner_period = 0.1;
  double follower_period = kFollowerPeriodS;
  double log_period = 0.1;  // trajectory.csv and planner.csv rows
};

/// One trajectory sample (trajectory.csv row).
struct TrajectorySample {
  double t, x, y, z, roll, pitch, yaw, v, omega, ltr;  // m, deg, m/s, rad/s
};

/// What an observer (renderer, progress bar) may look at while a run goes on.
struct RunView {
  const ScenarioSpec& spec;
  const engine::Terrain& terrain;
  const engine::VehicleSim& sim;
  const engine::ElevationMap& map;
  const planner::Planner& planner;  // the one chosen by planner.name
  const planner::Plan& plan;
  const std::vector<TrajectorySample>& trajectory;
  Eigen::Vector2d goal;
  std::optional<Outcome> outcome;  // none while running
};

/// Thread CPU time (s) a run spent in each phase, filled when RunObserver::profile is set. Timing
/// only: nothing in the run reads it, so its state and trajectory_hash are the same either way.
struct LoopProfile {
  double physics_s = 0;   // VehicleSim::step: Bullet step and monitor (main thread)
  double follower_s = 0;  // Follower::command (main thread)
  double logging_s = 0;   // trajectory samples, events, scenario hooks, progress (main thread)
  double lidar_s = 0;     // LiDAR scans (the worker thread when sensing is pipelined)
  double map_s = 0;       // elevation map update and the planner's view
  double planner_s = 0;   // Planner::tick
  double main_cpu_s = 0;  // the main thread over the whole loop, settling included
  double wait_s = 0;      // wall time the main thread waited for the worker
  long steps = 0;         // physics steps
  long ticks = 0;         // planner ticks
};

/// Hooks into a run; all optional.
struct RunObserver {
  /// Called every `frame_every_s` of sim time (0 = never; at the first planner tick at or after
  /// each due time, when no sensing or planning runs, so the view's map, hap and plan agree) and
  /// once at the end (`final`). Must only read the view: the run's outcome never depends on it.
  double frame_every_s = 0;
  std::function<void(const RunView&, bool final)> frame;
  /// Called every progress_every_s of sim time.
  double progress_every_s = 0;
  std::function<void(const RunView&)> progress;
  /// When set, the run adds its per-phase thread CPU times here.
  LoopProfile* profile = nullptr;
  /// When set, the run records every planner tick's inputs and plan here (scenarios/
  /// planner_trace.h; ~4 bytes per map cell per tick). Copies only: the run is the same either way.
  PlannerTrace* planner_trace = nullptr;
};

/// Everything a run produced; write() puts it in a run folder (docs/cli.md).
struct RunRecord {
  nlohmann::json result;  // result.json
  std::vector<TrajectorySample> trajectory;
  std::string planner_csv;   // planner.csv
  std::string events_jsonl;  // events.jsonl
  // how the run ended: any outcome but traversed (core/outcome.h); set by runScenario
  Outcome outcome = Outcome::physics_error;
  DrawList overlays;  // the planner's state at the end (tree, graph, hazards, path, ...)
  // the explored mask at the end: explored_cols x explored_rows cells of `resolution` m from
  // explored_origin (world xy), 1 = seen
  std::vector<uint8_t> explored;
  int explored_cols = 0, explored_rows = 0;
  double explored_resolution = 0;
  Eigen::Vector2d explored_origin{0, 0};
  /// Exit code (docs/cli.md): 0 reached, 1 anything else.
  int exitCode() const { return outcome == Outcome::reached ? 0 : 1; }
};

/// Runs a loaded scenario to an outcome. Script errors in callbacks throw InputError.
/// `world` sets the physics world (its time step and wheel contact; benchmarks compare them).
RunRecord runScenario(Scenario& scenario, const RunObserver& observer = {},
                      const LoopRates& rates = {}, const engine::WorldDef& world = {});

/// Writes trajectory.csv, planner.csv, events.jsonl, scenario.lua and the modules it required
/// (lib/<name>.lua) into `dir` (created), each through a temporary name and a rename.
void writeRunFolder(const RunRecord& record, const ScenarioSpec& spec, const std::string& dir);
/// Writes `dir`/result.json: the run's commit point, written after everything else.
void writeRunResult(const RunRecord& record, const std::string& dir);

/// trajectory.csv text.
std::string trajectoryCsv(const std::vector<TrajectorySample>& trajectory);
/// `sample` as trajectory.csv holds it (each field at the file's decimals), so that a picture of
/// the record equals one drawn from the file.
TrajectorySample asWritten(const TrajectorySample& sample);

}  // namespace hapsim::scenarios
