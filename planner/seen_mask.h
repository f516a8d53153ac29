#pragma once
// SeenMask: every cell of the map's world lattice the planner has ever seen known, kept after
// the robot-centric window has moved on and forgotten it. One bit per cell, in 64 x 64 tiles.
//
// The window forgets the ground it leaves, so a leaf at the window's edge over ground the robot
// explored earlier borders unknown cells and reads as a frontier (∇ small) again; the mask lets ∇
// count those cells as known (HapParams::frontier_seen_memory). It is never read for
// feasibility: an edge is still judged on the heights the window holds now.

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>

#include "core/map_view.h"

namespace hapsim::planner {

class SeenMask {
 public:
  /// Forgets every cell.
  void clear();
  /// Marks every known cell of the map. A map of another resolution than the last one's starts
  /// the mask afresh (its lattice is another).
  void mark(const MapView& map) { mark(map, map.minCorner(), map.maxCorner()); }
  /// Marks the known cells of the map whose centres lie in the world box [lo, hi] (m): the part
  /// of a large map the planner looks at, so that the work per tick is the window's.
  void mark(const MapView& map, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  /// True if the map's cell (ix, iy), which may lie outside the window, was ever marked.
  bool seen(const MapView& map, int ix, int iy) const;
  /// Tiles held (each kTile x kTile cells).
  std::size_t tiles() const { return tiles_.size(); }
  /// Heap bytes (tiles and the hash table's buckets).
  std::size_t bytes() const;

  static constexpr int kTile = 64;

 private:
  using Tile = std::array<std::uint64_t, kTile>;  // row y of the tile: bit x
  // world lattice cell of the map's cell (0, 0): cell (ix, iy) is (base + ix, base + iy)
  static std::int64_t base(double origin, double res);
  static std::uint64_t key(std::int64_t tx, std::int64_t ty);

  double res_ = 0.0;
  std::unordered_map<std::uint64_t, Tile> tiles_;
};

}  // namespace hapsim::planner
