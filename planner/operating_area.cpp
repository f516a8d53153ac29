#include "planner/operating_area.h"

namespace hapsim::planner {

namespace {

// the first and last of n cells whose centre coordinate `centre(i)` lies in [lo, hi]; the centres
// increase with i, so the inside cells are one run (first > last when there is none)
template <class Centre>
void insideRun(int n, double lo, double hi, const Centre& centre, int& first, int& last) {
  first = 1;
  last = 0;
  for (int i = 0; i < n; ++i) {
    const double c = centre(i);
    if (!(c >= lo && c <= hi)) continue;
    if (first > last) first = i;
    last = i;
  }
}

}  // namespace

FencedMap::FencedMap(const MapView& map, const OperatingArea* area)
    : map_(map), cols_(map.cols()), rows_(map.rows()) {
  if (!area) return;
  wall_z_ = area->wall_z;
  // cellCenter() per axis: the same test as Box2::contains on each cell's centre
  insideRun(
      cols_, area->box.lo.x(), area->box.hi.x(), [&](int ix) { return map.cellCenter(ix, 0).x(); },
      ix_lo_, ix_hi_);
  insideRun(
      rows_, area->box.lo.y(), area->box.hi.y(), [&](int iy) { return map.cellCenter(0, iy).y(); },
      iy_lo_, iy_hi_);
}

void FencedMap::copyTo(GridMap& out) const {
  if (const auto* grid = dynamic_cast<const GridMap*>(&map_)) {
    out = *grid;  // one bulk copy of the heights
  } else {
    if (out.cols() != cols_ || out.rows() != rows_ || out.resolution() != resolution())
      out = GridMap(cols_, rows_, resolution(), origin());
    out.setOrigin(origin());
    for (int iy = 0; iy < rows_; ++iy)
      for (int ix = 0; ix < cols_; ++ix) out.set(ix, iy, map_.height(ix, iy));
  }
  if (!fencesAny()) return;
  for (int iy = 0; iy < rows_; ++iy)
    for (int ix = 0; ix < cols_; ++ix)
      if (outside(ix, iy)) out.set(ix, iy, wall_z_);
}

}  // namespace hapsim::planner
