#pragma once
// planner::SpatialHash: a grid index of 2D points keyed by small integer ids.
//
// Cells of `cell` metres fold onto a side x side table (side a power of two, the world wraps
// around it), so memory is fixed by the table, not by how far the robot drove. Each id stores its
// position and the next id in its slot's chain (intrusive singly linked lists). When the load
// passes kMaxLoad ids per slot the side doubles, so the Full Tree keeps short chains too.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hapsim::planner {

class SpatialHash {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  /// `cell`: cell edge (m), best near the usual query radius; `side`: initial table side (cells,
  /// rounded up to a power of two).
  explicit SpatialHash(double cell = 1.0, int side = 16);

  /// Removes every id; keeps the table size.
  void clear();
  /// Adds id at p (m). The id must not be present.
  void insert(std::uint32_t id, const Eigen::Vector2f& p);
  /// Removes id (must be present).
  void remove(std::uint32_t id);
  /// True if id is present.
  bool contains(std::uint32_t id) const { return id < next_.size() && next_[id] != kAbsent; }
  /// Position stored for id (m).
  const Eigen::Vector2f& position(std::uint32_t id) const { return pos_[id]; }
  /// Number of ids present.
  std::size_t size() const { return count_; }

  /// Calls f(id, squared distance) for each id within r (m) of c, in a fixed order.
  template <class F>
  void forEachWithin(const Eigen::Vector2d& c, double r, F&& f) const;
  /// Id nearest to c, or kNone when empty; ties go to the id met first (fixed order).
  std::uint32_t nearest(const Eigen::Vector2d& c) const;
  /// True if any id lies strictly within r (m) of c.
  bool anyWithin(const Eigen::Vector2d& c, double r) const;

  /// Heap bytes held (table, chains and positions).
  std::size_t bytes() const;

 private:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFEu;
  static constexpr std::size_t kMaxLoad = 4;

  std::int64_t cellCoord(double v) const;
  std::size_t slotOf(std::int64_t cx, std::int64_t cy) const {
    return static_cast<std::size_t>(cx & mask_) | (static_cast<std::size_t>(cy & mask_) << shift_);
  }
  void grow();

  double cell_;
  int shift_ = 0;                     // log2(side)
  std::int64_t mask_ = 0;             // side - 1
  std::vector<std::uint32_t> heads_;  // per slot: first id or kNone
  std::vector<std::uint32_t> next_;   // per id: next id in chain, kNone, or kAbsent
  std::vector<Eigen::Vector2f> pos_;  // per id
  std::size_t count_ = 0;
};

template <class F>
void SpatialHash::forEachWithin(const Eigen::Vector2d& c, double r, F&& f) const {
  if (count_ == 0) return;
  const double r2 = r * r;
  const std::int64_t x0 = cellCoord(c.x() - r), x1 = cellCoord(c.x() + r);
  const std::int64_t y0 = cellCoord(c.y() - r), y1 = cellCoord(c.y() + r);
  const std::int64_t side = mask_ + 1;
  auto visitSlot = [&](std::size_t slot) {
    for (std::uint32_t id = heads_[slot]; id != kNone; id = next_[id]) {
      const double dx = pos_[id].x() - c.x(), dy = pos_[id].y() - c.y();
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r2) f(id, d2);
    }
  };
  if (x1 - x0 + 1 >= side || y1 - y0 + 1 >= side) {
    for (std::size_t s = 0; s < heads_.size(); ++s) visitSlot(s);  // the query covers the table
    return;
  }
  for (std::int64_t cy = y0; cy <= y1; ++cy)
    for (std::int64_t cx = x0; cx <= x1; ++cx) visitSlot(slotOf(cx, cy));
}

}  // namespace hapsim::planner
