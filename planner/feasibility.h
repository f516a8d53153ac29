#pragma once
// Edge feasibility (Eq. 3-4) and the known-area fraction ∇ (Eq. 6), read from a MapView.

#include <Eigen/Core>
#include <cstdint>

#include "core/map_view.h"
#include "planner/params.h"
#include "planner/seen_mask.h"

namespace hapsim::planner {

/// Outcome of an edge check. too_steep, too_bumpy and body_contact count as a failed connection
/// for the saturated vector: unknown or outside cells say nothing about the terrain.
enum class EdgeResult : std::uint8_t { ok, too_steep, too_bumpy, body_contact, unknown, outside };

/// Result of checkEdge.
struct EdgeCheck {
  EdgeResult result = EdgeResult::ok;
  double max_slope = 0.0;   ///< largest ℓ_i seen (ratio)
  double slope_sum = 0.0;   ///< Σℓ_i, rescaled to the reference segment count (see checkEdge)
  double mean_slope = 0.0;  ///< Σ|Δh_i| / L: the edge's mean gradability (ratio), Γ's term
  int segments = 0;         ///< n used
  bool ok() const { return result == EdgeResult::ok; }
  /// True for the terrain failures that set a sector bit.
  bool terrainFailure() const {
    return result == EdgeResult::too_steep || result == EdgeResult::too_bumpy ||
           result == EdgeResult::body_contact;
  }
};

/// Meta-segment count for an edge of planar length L (m): ceil(L / meta_segment_length) when that
/// is set, else meta_segments.
int metaSegmentsFor(double length, const HapParams& p);

/// Splits a→b into n = max(metaSegmentsFor(L), min_segments) meta-segments, ℓ_i = |Δh_i| / Δl_i
/// from map heights (bilinear). Infeasible if any ℓ_i > slope_max or Σℓ_i > slope_sum_max, where
/// Σℓ is rescaled by metaSegmentsFor(L) / n so β keeps its meaning when more samples are taken
/// (graph edges pass min_segments = one per cell). Unknown samples fail when
/// unknown_is_infeasible; with it off they are skipped (the segment is not judged). With
/// footprint_half_width > 0 the two parallel lines at ±half width must pass too, and so must
/// the cross slope |h_side - h_centre| / half width at every station (a wall parallel to the
/// edge only shows across); the first failure decides, mean_slope is the centre line's.
/// Then, with body_length > 0, checkBody.
EdgeCheck checkEdge(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const HapParams& p, int min_segments = 0);

/// The planner's rule for where a path may end (HapParams::node_clearance_ahead): the robot stops
/// there with the front half of its body ahead, so the strip node_clearance_ahead beyond `end`
/// along `heading` (unit) must pass checkEdge too. Always true when node_clearance_ahead is 0.
bool clearAheadOfEnd(const MapView& map, const Eigen::Vector2d& end, const Eigen::Vector2d& heading,
                     const HapParams& p);

/// The body over the ground along a→b (HapParams::body_length): at stations half a map cell
/// apart from a to b, the vehicle heads along the edge with its four wheels, circles of
/// body_wheel_radius, resting on the heights of its two tracks (±body_track / 2) at
/// ±body_wheelbase / 2 from the station. The chassis' underside, body_clearance above the plane
/// of the wheels' lowest points, must stay above every height of the centre line within
/// ±body_length / 2 of the station; body_contact where it does not. A station with an unknown
/// sample under a wheel is not judged, nor an unknown sample under the body. Always ok when
/// body_length is 0.
EdgeCheck checkBody(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const HapParams& p);

/// The turn-on-the-spot check around a node at `c`: `spokes` lines from c out to
/// turn_clearance_radius, each judged as an edge's centre line (every ℓ ≤ slope_max), one
/// sample per map cell at least. β is not applied (a spoke is not driven along), and unknown
/// samples are skipped: a node is grown where the LiDAR's rings still leave gaps, so this catches
/// what was sensed (a step, a wall, a pit's far side); an unseen drop is the follower's turn
/// check (Follower::command), made where the robot stands. Always ok when turn_clearance_radius
/// is 0.
EdgeCheck checkTurnClearance(const MapView& map, const Eigen::Vector2d& c, const HapParams& p,
                             int spokes = 16);

/// ∇ = S_o / S_a: known cells among the map-aligned cells whose centres lie within r (m) of c,
/// cells outside the window counting as unknown. 0 = nothing known, 1 = all known. With `seen`,
/// a cell the map does not know now counts as known if the mask saw it known before. With
/// `readable`, a cell counts only if its four neighbours count too (HapParams::frontier_readable).
double knownFraction(const MapView& map, const Eigen::Vector2d& c, double r,
                     const SeenMask* seen = nullptr, bool readable = false);

/// True if a known cell whose centre lies within r (m) of c is lower than the map's height at c
/// by more than `slope` times its distance: c stands at the rim of a descent steeper than α.
/// False where the height at c is unknown.
bool dropWithin(const MapView& map, const Eigen::Vector2d& c, double r, double slope);

}  // namespace hapsim::planner
