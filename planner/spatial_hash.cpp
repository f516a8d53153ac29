#include "planner/spatial_hash.h"

#include <cassert>
#include <cmath>
#include <limits>

namespace hapsim::planner {

SpatialHash::SpatialHash(double cell, int side) : cell_(cell) {
  assert(cell > 0.0 && side > 0);
  while ((1 << shift_) < side) ++shift_;
  mask_ = (std::int64_t{1} << shift_) - 1;
  heads_.assign(static_cast<std::size_t>(1) << (2 * shift_), kNone);
}

std::int64_t SpatialHash::cellCoord(double v) const {
  return static_cast<std::int64_t>(std::floor(v / cell_));
}

void SpatialHash::clear() {
  heads_.assign(heads_.size(), kNone);
  next_.assign(next_.size(), kAbsent);
  count_ = 0;
}

void SpatialHash::insert(std::uint32_t id, const Eigen::Vector2f& p) {
  if (id >= next_.size()) {
    next_.resize(id + 1, kAbsent);
    pos_.resize(id + 1, Eigen::Vector2f::Zero());
  }
  assert(next_[id] == kAbsent);
  pos_[id] = p;
  const std::size_t slot = slotOf(cellCoord(p.x()), cellCoord(p.y()));
  next_[id] = heads_[slot];
  heads_[slot] = id;
  ++count_;
  if (count_ > kMaxLoad * heads_.size()) grow();
}

void SpatialHash::remove(std::uint32_t id) {
  assert(contains(id));
  const std::size_t slot = slotOf(cellCoord(pos_[id].x()), cellCoord(pos_[id].y()));
  std::uint32_t* link = &heads_[slot];
  while (*link != id) {
    assert(*link != kNone);
    link = &next_[*link];
  }
  *link = next_[id];
  next_[id] = kAbsent;
  --count_;
}

void SpatialHash::grow() {
  ++shift_;
  mask_ = (std::int64_t{1} << shift_) - 1;
  heads_.assign(static_cast<std::size_t>(1) << (2 * shift_), kNone);
  // re-chain in id order so the layout depends only on the set of ids
  for (std::uint32_t id = static_cast<std::uint32_t>(next_.size()); id-- > 0;) {
    if (next_[id] == kAbsent) continue;
    const std::size_t slot = slotOf(cellCoord(pos_[id].x()), cellCoord(pos_[id].y()));
    next_[id] = heads_[slot];
    heads_[slot] = id;
  }
}

std::uint32_t SpatialHash::nearest(const Eigen::Vector2d& c) const {
  if (count_ == 0) return kNone;
  const std::int64_t cx = cellCoord(c.x()), cy = cellCoord(c.y());
  const std::int64_t side = mask_ + 1;
  std::uint32_t best = kNone;
  double best2 = std::numeric_limits<double>::infinity();
  auto visitSlot = [&](std::size_t slot) {
    for (std::uint32_t id = heads_[slot]; id != kNone; id = next_[id]) {
      const double dx = pos_[id].x() - c.x(), dy = pos_[id].y() - c.y();
      const double d2 = dx * dx + dy * dy;
      if (d2 < best2 || (d2 == best2 && id < best)) best2 = d2, best = id;
    }
  };
  for (std::int64_t ring = 0;; ++ring) {
    if (2 * ring + 1 >= side) {
      for (std::size_t s = 0; s < heads_.size(); ++s) visitSlot(s);  // every slot, once
      return best;
    }
    // the square ring at Chebyshev distance `ring` around (cx, cy)
    for (std::int64_t dy = -ring; dy <= ring; ++dy) {
      const bool edge_row = dy == -ring || dy == ring;
      for (std::int64_t dx = -ring; dx <= ring; dx += edge_row ? 1 : 2 * ring)
        visitSlot(slotOf(cx + dx, cy + dy));
    }
    // anything unseen lies at least `ring` whole cells away
    if (best != kNone) {
      const double reach = static_cast<double>(ring) * cell_;
      if (best2 <= reach * reach) return best;
    }
  }
}

bool SpatialHash::anyWithin(const Eigen::Vector2d& c, double r) const {
  bool found = false;
  forEachWithin(c, r, [&](std::uint32_t, double d2) { found = found || d2 < r * r; });
  return found;
}

std::size_t SpatialHash::bytes() const {
  return heads_.capacity() * sizeof(std::uint32_t) + next_.capacity() * sizeof(std::uint32_t) +
         pos_.capacity() * sizeof(Eigen::Vector2f);
}

}  // namespace hapsim::planner
