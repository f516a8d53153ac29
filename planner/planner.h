#pragma once
// planner::Planner: the seam between the closed loop and any planner (HAP, its ablations, the
// oracle, baselines, a user's own).
//
// Every planner period the loop hands a planner what the robot knows (the robot-centric MapView,
// its pose, the goal, an iteration budget and the run's one seeded Rng) and follows the path it
// returns. A planner is chosen by name from the registry (planner/registry.h). Only a planner
// that says usesGroundTruth() is given the true terrain (the oracle); results label it.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "core/draw_list.h"
#include "core/grid_map.h"
#include "core/map_view.h"
#include "core/rng.h"
#include "planner/draw_planner.h"
#include "planner/geometry.h"
#include "planner/hap.h"
#include "planner/operating_area.h"
#include "planner/params.h"

namespace hapsim::planner {

class Planner {
 public:
  virtual ~Planner() = default;

  /// The registry name it was made under ("hap", "oracle", ...).
  virtual std::string name() const = 0;

  /// One planning step. `map` is the robot-centric window (NaN = unknown), `pose` the robot's
  /// planar pose, `goal` the current goal (m), `budget` iteration counts (never seconds), `rng`
  /// the run's only random source. Returns the status, the path from the robot (x, y, ground z;
  /// z NaN where unknown), events and stats (Plan, planner/hap.h). Must be deterministic.
  virtual Plan tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
                    const Budget& budget, Rng& rng) = 0;

  /// The planner's state as overlays for the pictures. Default: the path and the subgoal.
  virtual void draw(const Plan& plan, DrawList& out, const MapView* map) const {
    (void)map;
    drawPath(plan, out);
    drawSubgoal(plan, out);
  }

  /// The mission's operating area (planner/operating_area.h). The map a tick gets is what the
  /// robot sensed; a planner must not drive beyond the area, and judges the map through
  /// fenced(map), where every cell outside it is a wall. Default: kept for fenced().
  virtual void setOperatingArea(const OperatingArea& area) { area_ = area; }

  /// True for a planner that needs the true terrain (only the oracle): the runner then calls
  /// setGroundTruth() before the first tick, and the run's results say `ground_truth: true`.
  virtual bool usesGroundTruth() const { return false; }
  /// The true terrain sampled at the map's resolution (NaN outside the operating area).
  virtual void setGroundTruth(std::shared_ptr<const GridMap> truth) { (void)truth; }

  /// The planner's own consistency checks; "" when they hold.
  virtual std::string checkInvariants() const { return {}; }

 protected:
  /// `map` fenced to the operating area (the map itself when none was set): the view a tick
  /// judges. It refers to `map`, which must outlive it.
  FencedMap fenced(const MapView& map) const { return FencedMap(map, area_ ? &*area_ : nullptr); }

 private:
  std::optional<OperatingArea> area_;  // setOperatingArea
};

}  // namespace hapsim::planner
