#pragma once
// Small MapViews for planner unit tests: an analytic height function (exact heightAt, so slopes
// are exact) and helpers for GridMaps.

#include <functional>

#include "core/grid_map.h"
#include "core/map_view.h"

namespace hapsim::planner::test {

/// A window whose heights come from a function of world xy (m); cells report the value at their
/// centre, heightAt() the exact value. `known(p)` false makes a point (and its cell) unknown.
class FunctionMap final : public MapView {
 public:
  FunctionMap(int cols, int rows, double res, Eigen::Vector2d origin,
              std::function<double(const Eigen::Vector2d&)> h,
              std::function<bool(const Eigen::Vector2d&)> known = {})
      : cols_(cols),
        rows_(rows),
        res_(res),
        origin_(origin),
        h_(std::move(h)),
        known_(std::move(known)) {}
  double resolution() const override { return res_; }
  int cols() const override { return cols_; }
  int rows() const override { return rows_; }
  Eigen::Vector2d origin() const override { return origin_; }
  float height(int ix, int iy) const override {
    if (ix < 0 || iy < 0 || ix >= cols_ || iy >= rows_) return GridMap::kUnknown;
    const Eigen::Vector2d c = cellCenter(ix, iy);
    if (known_ && !known_(c)) return GridMap::kUnknown;
    return static_cast<float>(h_(c));
  }
  double heightAt(const Eigen::Vector2d& p) const override {
    if (!contains(p) || (known_ && !known_(p))) return GridMap::kUnknown;
    return h_(p);
  }

 private:
  int cols_, rows_;
  double res_;
  Eigen::Vector2d origin_;
  std::function<double(const Eigen::Vector2d&)> h_;
  std::function<bool(const Eigen::Vector2d&)> known_;
};

/// A flat, fully known GridMap of cols x rows cells of res m with its lower-left corner at origin.
inline GridMap flatGrid(int cols, int rows, double res, Eigen::Vector2d origin, float h = 0.0f) {
  GridMap m(cols, rows, res, origin);
  m.fill([h](const Eigen::Vector2d&) { return h; });
  return m;
}

}  // namespace hapsim::planner::test
