#pragma once
// A closed-loop run's planner ticks, recorded with their exact inputs, and their replay through a
// fresh planner (`hapsim bench planner --from-run`).
//
// The runner records a trace when RunObserver::planner_trace is set: for every tick the view the
// planner got (a copy of the GridMap the worker built), the pose, the goal, the budget and the
// run's Rng as it stood before the tick (sensing draws from the same Rng between ticks, so the
// state is what a replay needs, not the seed), plus what came out (a hash of the plan, the Rng
// after the tick) and what the tick cost in the loop. Recording only copies: a run with a trace
// has the trajectory_hash of one without.
//
// A replay rebuilds the planner from the trace's name, parameters and operating area and ticks it
// through the recorded inputs in order (the planner keeps its tree and history graph between
// ticks); a planner is deterministic, so every replayed plan hashes as the recorded one.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/grid_map.h"
#include "core/rng.h"
#include "planner/geometry.h"
#include "planner/hap.h"
#include "planner/operating_area.h"
#include "planner/params.h"
#include "planner/planner.h"

namespace hapsim::scenarios {

/// One planner tick of a run: its inputs, a fingerprint of its output, its cost in the loop.
struct PlannerTickRecord {
  double t = 0;  ///< sim time the tick's pose was taken at (s)
  /// The planner's view: heights (m, NaN unknown) of cols x rows cells, origin and resolution.
  GridMap map{1, 1, 1.0, {0, 0}};
  planner::Pose2 pose;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  planner::Budget budget;
  Rng rng_before;               ///< the run's Rng as the tick got it
  Rng rng_after;                ///< and as the tick left it
  std::uint64_t plan_hash = 0;  ///< planHash() of the tick's plan
  double cpu_ms = 0;            ///< the tick's thread CPU time in the loop (ms)
  double wall_ms = 0;           ///< and its wall time (ms)
};

/// Everything needed to rebuild the run's planner and tick it as the run did.
struct PlannerTrace {
  std::string planner;        ///< registry name (planner/registry.h)
  planner::HapParams params;  ///< the scenario's parameters, before the planner's adjust()
  planner::OperatingArea operating_area;  ///< the run's fence; the maps are the sensed views
  /// The true terrain, only for a planner that uses it (the oracle); null otherwise.
  std::shared_ptr<const GridMap> ground_truth;
  std::vector<PlannerTickRecord> ticks;

  /// Heap and record bytes the trace holds (the maps are most of it).
  std::size_t bytes() const;
};

/// FNV-1a over everything a plan says, field by field: status, unreachable reason, closest
/// approach, path, subgoal, global flag, events, stats. Equal plans hash equal in any process.
std::uint64_t planHash(const planner::Plan& plan);

/// Ticks a fresh planner through a trace's recorded inputs, one tick at a time, in order.
class PlannerReplay {
 public:
  /// Builds the planner as the runner did (makePlanner, operating area, ground truth). The trace
  /// must outlive the replay.
  explicit PlannerReplay(const PlannerTrace& trace);

  /// Whether recorded ticks are left to replay.
  bool more() const { return next_ < trace_.ticks.size(); }
  /// Index of the tick next() replays.
  std::size_t index() const { return next_; }
  /// Replays the next tick from its recorded inputs (the Rng restored to its recorded state) and
  /// returns the plan. Nothing else is done here, so timing the call times the planner's tick.
  planner::Plan next();
  /// After next(): whether the replayed tick left the Rng as the recorded one did (it drew the
  /// same random numbers).
  bool rngMatches() const { return rng_ == trace_.ticks[next_ - 1].rng_after; }

 private:
  const PlannerTrace& trace_;
  std::unique_ptr<planner::Planner> planner_;
  Rng rng_;
  std::size_t next_ = 0;
};

/// What one replay of a whole trace gave against the recording.
struct ReplayCheck {
  std::size_t ticks = 0;
  std::size_t mismatched = 0;  ///< ticks whose plan hash or Rng after differ from the recording
  long first_mismatch = -1;    ///< index of the first such tick, -1 when none
  std::vector<std::uint64_t> plan_hashes;  ///< the replayed plans' hashes, in order
};

/// Replays the whole trace once, untimed, and compares each tick with the recording.
ReplayCheck replayAndCheck(const PlannerTrace& trace);

}  // namespace hapsim::scenarios
