#include "planner/seen_mask.h"

#include <algorithm>
#include <cmath>

namespace hapsim::planner {
namespace {

// floor division, for negative lattice cells too
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

}  // namespace

std::int64_t SeenMask::base(double origin, double res) {
  // the lattice cell holding the centre of map cell 0: exact whether or not the window's
  // origin lies on the lattice
  return static_cast<std::int64_t>(std::floor(origin / res + 0.5));
}

std::uint64_t SeenMask::key(std::int64_t tx, std::int64_t ty) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) |
         static_cast<std::uint32_t>(ty);
}

void SeenMask::clear() { tiles_.clear(); }

void SeenMask::mark(const MapView& map, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double res = map.resolution();
  if (res != res_) {
    tiles_.clear();
    res_ = res;
  }
  const Eigen::Vector2d o = map.origin();
  if (!lo.allFinite() || !hi.allFinite()) return;
  // the cells whose centres lie in the box, clipped to the window (in doubles first: a box far
  // from the window must not overflow the cast)
  auto first = [&](double v, double origin, int n) {
    return static_cast<int>(
        std::clamp(std::ceil((v - origin) / res - 0.5), 0.0, static_cast<double>(n)));
  };
  auto last = [&](double v, double origin, int n) {
    return static_cast<int>(std::clamp(std::floor((v - origin) / res - 0.5), -1.0, n - 1.0));
  };
  const int ix0 = first(lo.x(), o.x(), map.cols()), ix1 = last(hi.x(), o.x(), map.cols());
  const int iy0 = first(lo.y(), o.y(), map.rows()), iy1 = last(hi.y(), o.y(), map.rows());
  const std::int64_t bx = base(o.x(), res), by = base(o.y(), res);
  for (int iy = iy0; iy <= iy1; ++iy) {
    const std::int64_t gy = by + iy;
    const std::int64_t ty = floorDiv(gy, kTile);
    const int row = static_cast<int>(gy - ty * kTile);
    // one tile lookup per run of cells that share a tile
    for (int ix = ix0; ix <= ix1;) {
      const std::int64_t gx = bx + ix;
      const std::int64_t tx = floorDiv(gx, kTile);
      const int x0 = static_cast<int>(gx - tx * kTile);
      const int run = std::min(kTile - x0, ix1 + 1 - ix);
      std::uint64_t bits = 0;
      for (int k = 0; k < run; ++k)
        if (map.known(ix + k, iy)) bits |= std::uint64_t{1} << (x0 + k);
      if (bits != 0) tiles_[key(tx, ty)][row] |= bits;  // a new tile starts all zero
      ix += run;
    }
  }
}

bool SeenMask::seen(const MapView& map, int ix, int iy) const {
  if (map.resolution() != res_ || tiles_.empty()) return false;
  const Eigen::Vector2d o = map.origin();
  const std::int64_t gx = base(o.x(), res_) + ix, gy = base(o.y(), res_) + iy;
  const std::int64_t tx = floorDiv(gx, kTile), ty = floorDiv(gy, kTile);
  const auto it = tiles_.find(key(tx, ty));
  if (it == tiles_.end()) return false;
  return (it->second[gy - ty * kTile] >> (gx - tx * kTile)) & 1u;
}

std::size_t SeenMask::bytes() const {
  // a node holds the key, the tile and the chain's next pointer
  return tiles_.size() * (sizeof(std::uint64_t) + sizeof(Tile) + sizeof(void*)) +
         tiles_.bucket_count() * sizeof(void*);
}

}  // namespace hapsim::planner
