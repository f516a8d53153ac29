#include "core/grid_map.h"

#include <cassert>

namespace hapsim {

GridMap::GridMap(int cols, int rows, double resolution, const Eigen::Vector2d& origin)
    : cols_(cols),
      rows_(rows),
      resolution_(resolution),
      origin_(origin),
      heights_(static_cast<size_t>(cols) * rows, kUnknown) {
  assert(cols > 0 && rows > 0 && resolution > 0);
}

}  // namespace hapsim
