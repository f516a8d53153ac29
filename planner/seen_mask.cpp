#include "planner/seen_mask.h"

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

void SeenMask::mark(const MapView& map) {
  const double res = map.resolution();
  if (res != res_) {
    tiles_.clear();
    res_ = res;
  }
  const Eigen::Vector2d o = map.origin();
  const std::int64_t bx = base(o.x(), res), by = base(o.y(), res);
  const int cols = map.cols(), rows = map.rows();
  for (int iy = 0; iy < rows; ++iy) {
    const std::int64_t gy = by + iy;
    const std::int64_t ty = floorDiv(gy, kTile);
    const int row = static_cast<int>(gy - ty * kTile);
    // one tile lookup per run of cells that share a tile
    for (int ix = 0; ix < cols;) {
      const std::int64_t gx = bx + ix;
      const std::int64_t tx = floorDiv(gx, kTile);
      const int x0 = static_cast<int>(gx - tx * kTile);
      const int run = std::min(kTile - x0, cols - ix);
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
