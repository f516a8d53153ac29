#pragma once
// One edge of the sample tried by one vehicle: the planner's view sensed on the way to it, the
// feasibility check at every (α, β) on that view and on the true map, and a physical drive per
// speed on a patch of the terrain. Deterministic per edge, so any subset of the trials in any
// process gives the same answers.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/map_view.h"
#include "core/outcome.h"
#include "planner/params.h"
#include "scenarios/validation/edge_plan.h"
#include "scenarios/validation/spec.h"
#include "scenarios/validation/terrain.h"

namespace hapsim::scenarios {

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

/// The planner's judgement of a path a→b that ends at b, as every trial's drive does: the edge
/// passes planner::checkEdge, and b passes the planner's path-end rule (planner::clearAheadOfEnd;
/// without it a bumper against a rock just past the end counts against α).
bool acceptAsPathEnd(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const planner::HapParams& p);

/// Runs one edge for one vehicle on its (built) terrain. Deterministic: the same spec and edge
/// give the same trial in any process, whatever ran before.
EdgeTrial runEdgeTrial(const ValidateSpec& spec, const ValidationTerrain& terrain,
                       const PlannedEdge& edge, int vehicle);

}  // namespace hapsim::scenarios
