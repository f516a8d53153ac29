#pragma once
// Gap filling: the planner's view of the elevation map with the LiDAR's ring gaps closed.
//
// A spinning LiDAR sees the ground in rings; between two rings the map stays unknown, and with
// bilinear sampling a one-cell-wide ring is never usable. Like the inpainting filters used with
// elevation_mapping, fillGaps() closes short gaps: an unknown cell with known cells on both sides
// of it along x (or y), at most `max_gap` cells apart, takes the linear interpolation between them
// (the mean of the x and y interpolations when both apply). Longer gaps — the unseen far side of a
// hill, the shadow of a rock — stay unknown. Known cells are copied unchanged.

#include <Eigen/Geometry>
#include <vector>

#include "core/grid_map.h"
#include "core/map_view.h"

namespace hapsim::engine {

/// Copies `in` into `out` (resized and moved to the same window) and fills gaps of at most
/// `max_gap` unknown cells along rows and columns.
void fillGaps(const MapView& in, int max_gap, GridMap& out);

/// The gaps a LiDAR at `sensor` may leave in front of a step no higher than `step_max`: the ray
/// that grazes a rim descends at (sensor z - ground) / d per metre at range d, so a step of
/// step_max hides a strip step_max * d / (sensor z - ground) long behind it. A run of unknown
/// cells no longer than that may be a ring gap, or a hidden step the vehicle can take; a longer
/// one may hide a drop it cannot, and stays unknown.
struct GapRule {
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();  ///< LiDAR position (world, m)
  double step_max = 0.135;   ///< the highest step that may hide in a gap (m): ground clearance
  double min_height = 0.45;  ///< the sensor's height above the run's ground is taken as at least
                             ///< this (m): its mount height
  double min_range = 1.7;    ///< ranges below this count as this (m): the blind zone's cells
                             ///< were seen from at least the first ring's range
  int max_gap = 40;          ///< never more cells than this
};

/// As above with the run's allowed length from `rule`: a run between known cells a and b is
/// filled when its length is at most rule.step_max * d / h, with d the range from the sensor to
/// the nearer of a and b (at least min_range) and h the sensor's height above the lower of them
/// (at least min_height).
void fillGaps(const MapView& in, const GapRule& rule, GridMap& out);

/// Where fillBlindZone() may interpolate, as distances from the robot's centre (m).
struct BlindZone {
  double radius = 2.5;       ///< unknown cells up to this far out may be filled
  double own_radius = 0.7;   ///< the inward known height must lie this close: the robot's own
                             ///< footprint, which proprioception knows
  double ring_radius = 5.0;  ///< the outward known height is searched for this far out
};

/// Which cells the LiDAR's blind zone has covered since the run began: the mount geometry hides
/// the ground within the blind radius of every pose, but a cell that some earlier pose had
/// farther out, in the LiDAR's view, and that is still unknown was hidden by the terrain itself:
/// the side of a drop-off below its rim, the far side of a crest. hidden() is true while every
/// pose so far lies within `radius` of the cell, which once the robot has moved is the ground
/// round its start that no scan could reach.
class BlindHistory {
 public:
  explicit BlindHistory(double radius) : radius_(radius) {}
  /// One more pose (the robot's centre, m).
  void add(const Eigen::Vector2d& xy);
  /// True while every pose added lies within the radius of `p`.
  bool hidden(const Eigen::Vector2d& p) const;

 private:
  double radius_;
  std::vector<Eigen::Vector2d> poses_;  // the poses, at least a few centimetres apart
  bool expired_ = false;                // no cell is within the radius of every pose any more
};

/// The ground under the robot: the plane its footprint stands on, z = z0 + slope · (p - center).
struct Footing {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< the robot's centre (m)
  double z = 0.0;                                    ///< the plane's height at the centre (m)
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();   ///< dz/dx, dz/dy
  double heightAt(const Eigen::Vector2d& p) const { return z + slope.dot(p - center); }
};

/// Fills the sensor's blind zone around the robot in `map`: an unknown cell within `zone.radius`
/// of the robot gets the radial interpolation between the first known cell inward (or, failing
/// that, the footing's plane: the ground under the robot) and the first known cell outward. The
/// result is continuous with both the robot's footprint and the first LiDAR ring, so the planner
/// sees no step at the rim of the blind zone.
///
/// The fill only bridges what the mount geometry hides, never a shadow: the inward known cell
/// must be the footprint (within `zone.own_radius`). Sensed ground between the footprint and the
/// cell means the cell was in view from an earlier pose and is unknown because something hid
/// it: the far side of a drop-off's rim, whose bottom a fill would turn into a gentle ramp (from
/// a rim 2.4 m away to a pit's far side 5 m away, a 2 m drop reads as 23 degrees). Such cells
/// stay unknown, and unknown is never driven on.
///
/// `history` (optional) narrows the fill to the cells it says are hidden(): a robot that drove
/// up to a rim has the pit below it in its blind zone, but saw (or rather did not see) those cells
/// on the way, and a fill would bridge the rim to the floor beyond as a gentle ramp.
///
/// `area` (optional) is the operating area. Where the ray from the robot through a cell leaves it
/// within `zone.radius` before any known cell, there is no ring to reach: the terrain ends where
/// the first ring would land (a simulated world ends in a void). Such a cell, between the robot and
/// the fence, takes the footing's plane, so that edges leaving a robot that stands near the fence
/// have the ground beside its body; without it every edge's footprint strip starts on unknown cells
/// and the robot never moves. Cells beyond the area are left as they are: the planner treats them
/// as not drivable itself (planner/operating_area.h).
void fillBlindZone(GridMap& map, const Footing& footing, const BlindZone& zone,
                   const Eigen::AlignedBox2d* area = nullptr,
                   const BlindHistory* history = nullptr);

}  // namespace hapsim::engine
