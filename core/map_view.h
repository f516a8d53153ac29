#pragma once
// MapView: the only view of the terrain the planner ever gets; the engine's elevation map
// implements it.
//
// A robot-centric 2.5D elevation window: cols() x rows() square cells of resolution() metres.
// Cell (ix, iy) covers world xy [origin + (ix, iy) * res, origin + (ix + 1, iy + 1) * res).
// Indices are logical (0 .. cols-1, 0 .. rows-1) whatever storage the implementation uses
// (the engine's map is a circular buffer). Unknown cells have height NaN.

#include <Eigen/Core>
#include <cmath>

namespace hapsim {

class MapView {
 public:
  virtual ~MapView() = default;

  /// Cell edge length (m).
  virtual double resolution() const = 0;
  /// Number of cells along world x.
  virtual int cols() const = 0;
  /// Number of cells along world y.
  virtual int rows() const = 0;
  /// World xy (m) of the lower-left corner of cell (0, 0).
  virtual Eigen::Vector2d origin() const = 0;
  /// Height (m, world z) of a cell, NaN if unknown. Out-of-window indices return NaN.
  virtual float height(int ix, int iy) const = 0;

  /// Bilinear height (m) at a world point between cell centres; NaN if any of the four cells
  /// involved is unknown or outside the window. Implementations may override for speed.
  virtual double heightAt(const Eigen::Vector2d& p) const;

  /// Samples heights at n + 1 evenly spaced points from a to b (inclusive) into out[0..n].
  /// NaN marks an unknown sample. The default calls heightAt(); implementations may be faster.
  virtual void sampleSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int n,
                             double* out) const;

  // --- helpers derived from the virtuals above ---

  /// True if the cell is inside the window and its height is known.
  bool known(int ix, int iy) const { return !std::isnan(height(ix, iy)); }
  /// Window extent: lower-left and upper-right world xy (m).
  Eigen::Vector2d minCorner() const { return origin(); }
  Eigen::Vector2d maxCorner() const {
    return origin() + Eigen::Vector2d(cols() * resolution(), rows() * resolution());
  }
  /// True if the world point lies inside the window.
  bool contains(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d lo = minCorner(), hi = maxCorner();
    return p.x() >= lo.x() && p.y() >= lo.y() && p.x() < hi.x() && p.y() < hi.y();
  }
  /// Cell index containing a world point (may be outside the window).
  Eigen::Vector2i cellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - origin()) / resolution();
    return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
  }
  /// World xy of a cell centre.
  Eigen::Vector2d cellCenter(int ix, int iy) const {
    return origin() + resolution() * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
};

inline double MapView::heightAt(const Eigen::Vector2d& p) const {
  // bilinear between the four cell centres around p
  const Eigen::Vector2d q = (p - origin()) / resolution() - Eigen::Vector2d(0.5, 0.5);
  const int ix = static_cast<int>(std::floor(q.x()));
  const int iy = static_cast<int>(std::floor(q.y()));
  const double fx = q.x() - ix, fy = q.y() - iy;
  const double h00 = height(ix, iy), h10 = height(ix + 1, iy);
  const double h01 = height(ix, iy + 1), h11 = height(ix + 1, iy + 1);
  const double h0 = h00 + (h10 - h00) * fx;
  const double h1 = h01 + (h11 - h01) * fx;
  return h0 + (h1 - h0) * fy;  // NaN propagates from any unknown corner
}

inline void MapView::sampleSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int n,
                                   double* out) const {
  for (int i = 0; i <= n; ++i) {
    const double t = n == 0 ? 0.0 : static_cast<double>(i) / n;
    out[i] = heightAt(a + t * (b - a));
  }
}

}  // namespace hapsim
