#pragma once
// planner::OperatingArea: where a mission lets the robot drive, and the planner's view fenced to
// it.
//
// A user gives a real mission the area it may drive in; a simulated terrain needs one too, since
// it ends in a void the LiDAR never returns from, whose rim looks like an endless frontier. The
// map a planner is given is what the robot sensed; the planners and the follower read it through
// FencedMap, which makes every cell outside the area a known wall no edge can climb.

#include <Eigen/Core>
#include <limits>

#include "core/grid_map.h"
#include "core/map_view.h"
#include "planner/geometry.h"

namespace hapsim::planner {

/// The operating area and the wall the planner's view reads beyond it.
struct OperatingArea {
  Box2 box;          ///< world xy (m): a cell is inside when its centre lies in the box
  float wall_z = 0;  ///< height of the wall outside (m): above any ground the map may hold
};

/// A MapView over `map` in which every in-window cell whose centre lies outside the operating area
/// reads `wall_z`; every other read is the map's own (out-of-window cells stay unknown). Keeps a
/// reference to the map, which must outlive it. Without an area it is the map unchanged.
class FencedMap final : public MapView {
 public:
  FencedMap(const MapView& map, const OperatingArea* area);

  double resolution() const override { return map_.resolution(); }
  int cols() const override { return cols_; }
  int rows() const override { return rows_; }
  Eigen::Vector2d origin() const override { return map_.origin(); }
  float height(int ix, int iy) const override {
    const bool in_window = ix >= 0 && iy >= 0 && ix < cols_ && iy < rows_;
    return in_window && outside(ix, iy) ? wall_z_ : map_.height(ix, iy);
  }

  /// True when the centre of the window's cell (ix, iy) lies outside the area.
  bool outside(int ix, int iy) const {
    return ix < ix_lo_ || ix > ix_hi_ || iy < iy_lo_ || iy > iy_hi_;
  }
  /// True when some cell of the window lies outside the area: otherwise every read is the map's.
  bool fencesAny() const {
    return ix_lo_ > 0 || iy_lo_ > 0 || ix_hi_ < cols_ - 1 || iy_hi_ < rows_ - 1;
  }
  /// Copies the view into `out` (resized and moved to the map's window): a dense GridMap whose
  /// reads cost a GridMap's, for a planner that samples its view many times a tick.
  void copyTo(GridMap& out) const;

 private:
  const MapView& map_;
  int cols_, rows_;
  // the cells inside the area: ix_lo_..ix_hi_ by iy_lo_..iy_hi_ (an empty range when none)
  int ix_lo_ = std::numeric_limits<int>::min(), ix_hi_ = std::numeric_limits<int>::max();
  int iy_lo_ = std::numeric_limits<int>::min(), iy_hi_ = std::numeric_limits<int>::max();
  float wall_z_ = 0;
};

}  // namespace hapsim::planner
