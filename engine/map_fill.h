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

#include "planner/grid_map.h"
#include "planner/map_view.h"

namespace hapsim::engine {

/// Copies `in` into `out` (resized and moved to the same window) and fills gaps of at most
/// `max_gap` unknown cells along rows and columns.
void fillGaps(const planner::MapView& in, int max_gap, planner::GridMap& out);

/// Fills the sensor's blind zone around the robot in `map`: every unknown cell within `radius`
/// of `center` gets the radial interpolation between the first known cell inward (or, failing
/// that, `center_z`: the ground under the robot) and the first known cell outward (searched to
/// 2 x radius). Cells with nothing known outward stay unknown. The result is continuous with
/// both the robot's footprint and the first LiDAR ring, so the planner sees no step at the rim.
void fillBlindZone(planner::GridMap& map, const Eigen::Vector2d& center, double center_z,
                   double radius);

/// Fences the planner's view to an operating area: every cell whose centre lies outside `area`
/// gets `wall_z` (m), a known wall no edge can climb. A simulated terrain ends in a void the LiDAR
/// never returns from, so its rim looks like an endless frontier and the robot would drive off
/// it; a fence is what a user gives a real mission (the area it may drive in), not a sensed
/// height.
void fenceOutside(planner::GridMap& map, const Eigen::AlignedBox2d& area, float wall_z);

}  // namespace hapsim::engine
