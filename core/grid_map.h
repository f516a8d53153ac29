#pragma once
// GridMap: a plain dense MapView, for hand-made maps in tests and tools.

#include <limits>
#include <vector>

#include "core/map_view.h"

namespace hapsim {

class GridMap final : public MapView {
 public:
  /// A cols x rows grid of `resolution` m cells with lower-left corner at `origin`, all unknown.
  GridMap(int cols, int rows, double resolution, const Eigen::Vector2d& origin);

  double resolution() const override { return resolution_; }
  int cols() const override { return cols_; }
  int rows() const override { return rows_; }
  Eigen::Vector2d origin() const override { return origin_; }
  float height(int ix, int iy) const override {
    if (ix < 0 || iy < 0 || ix >= cols_ || iy >= rows_) return kUnknown;
    return heights_[static_cast<size_t>(iy) * cols_ + ix];
  }

  /// Sets one cell's height (m); NaN makes it unknown.
  void set(int ix, int iy, float h) { heights_[static_cast<size_t>(iy) * cols_ + ix] = h; }
  /// Moves the window (cells keep their values; only the frame changes).
  void setOrigin(const Eigen::Vector2d& origin) { origin_ = origin; }
  /// Fills every cell with f(cell centre) (m).
  template <class F>
  void fill(F&& f) {
    for (int iy = 0; iy < rows_; ++iy)
      for (int ix = 0; ix < cols_; ++ix) set(ix, iy, static_cast<float>(f(cellCenter(ix, iy))));
  }

  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

 private:
  int cols_, rows_;
  double resolution_;
  Eigen::Vector2d origin_;
  std::vector<float> heights_;
};

}  // namespace hapsim
