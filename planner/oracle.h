#pragma once
// The oracle: the shortest feasible path on the TRUE terrain, the yardstick of path quality
// (oracle_length_m, SPL) and a planner that can be driven. It is the only planner given ground
// truth.
//
// A* on the map-resolution lattice of cell centres, 16-connected (the 8 neighbours and the 8
// knight moves), every lattice edge judged by the planner's own checkEdge (α, β, the footprint
// strip, meta-segments) on the true heights; then a greedy shortcut over straight legs that pass
// the same check with one sample per cell at least (as HAP's own shortcut does). Unknown (NaN)
// cells are never entered. Deterministic: ties in the open list are broken by cell index.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "core/grid_map.h"
#include "planner/params.h"
#include "planner/planner.h"

namespace hapsim::planner {

/// Result of shortestFeasiblePath.
struct OraclePath {
  bool found = false;
  double length_m = 0.0;                   ///< after the shortcut (m); 0 when not found
  double lattice_length_m = 0.0;           ///< the lattice path's length before the shortcut (m)
  std::vector<Eigen::Vector2d> waypoints;  ///< start, ..., the end within tolerance of the goal
  std::size_t expanded = 0;                ///< cells taken off the open list
  std::size_t edge_checks = 0;             ///< checkEdge calls
};

/// Shortest feasible path from `start` to within `goal_tolerance` (m) of `goal` on `truth`
/// judged with `p`'s feasibility fields. The start connects to its cell's centre unchecked (the
/// robot stands there). Not found when the start's cell is unknown or no feasible lattice path
/// reaches a cell whose centre lies within the tolerance.
OraclePath shortestFeasiblePath(const MapView& truth, const Eigen::Vector2d& start,
                                const Eigen::Vector2d& goal, double goal_tolerance,
                                const HapParams& p);

/// The oracle as a Planner: plans on the true terrain at its first tick for a goal (the budget
/// does not limit it) and again when the robot strays farther than kReplanDistance from the path;
/// the path handed on starts at the robot and drops the waypoints passed.
class OraclePlanner final : public Planner {
 public:
  /// Validates `params` (std::invalid_argument).
  explicit OraclePlanner(const HapParams& params);

  std::string name() const override { return "oracle"; }
  Plan tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
            const Budget& budget, Rng& rng) override;
  void draw(const Plan& plan, DrawList& out, const MapView* map) const override;
  bool usesGroundTruth() const override { return true; }
  void setGroundTruth(std::shared_ptr<const GridMap> truth) override { truth_ = std::move(truth); }

  /// Distance from the path (m) beyond which the oracle plans again from where the robot is.
  static constexpr double kReplanDistance = 1.0;

 private:
  HapParams params_;
  std::shared_ptr<const GridMap> truth_;
  OraclePath path_;
  Eigen::Vector2d goal_{std::nan(""), std::nan("")};
  std::size_t next_ = 1;  // first waypoint not yet passed
  std::uint64_t tick_ = 0;
  std::uint64_t plans_ = 0;
};

}  // namespace hapsim::planner
