#include "scenarios/validation/terrain.h"

#include <algorithm>
#include <cmath>

#include "engine/terrain_edit.h"
#include "engine/terrain_stats.h"

namespace hapsim::scenarios {

namespace {

// true heights are cast down from this far above the highest surface (m)
constexpr double kTruthRayHeadroom = 1.0;

}  // namespace

ValidationTerrain buildValidationTerrain(const ValidateSpec& spec, size_t index) {
  const ValidateTerrain& vt = spec.terrains.at(index);
  ScenarioSpec tmp;
  tmp.file = spec.file;
  tmp.terrain = vt.terrain;
  ValidationTerrain out;
  out.terrain = buildTerrain(tmp);
  engine::scaleHeights(out.terrain, vt.z_scale);
  out.caster = std::make_unique<engine::RayCaster>(out.terrain, 1);
  const engine::TerrainStats st = engine::terrainStats(out.terrain);
  out.min_xy = st.min_xy;
  out.max_xy = st.max_xy;
  // the true map: cast straight down at every cell centre from above everything
  const double res = spec.map.resolution;
  const int cols = std::max(1, static_cast<int>(std::ceil((st.max_xy.x() - st.min_xy.x()) / res)));
  const int rows = std::max(1, static_cast<int>(std::ceil((st.max_xy.y() - st.min_xy.y()) / res)));
  double top = st.z_max;
  for (const auto& b : out.caster->obstacleBoxes()) top = std::max(top, b.max().z());
  top += kTruthRayHeadroom;
  const float reach = static_cast<float>(top - st.z_min + 2 * kTruthRayHeadroom);
  out.truth = std::make_unique<GridMap>(cols, rows, res, st.min_xy);
  const Eigen::Vector3f down(0, 0, -1);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      const Eigen::Vector2d c = out.truth->cellCenter(ix, iy);
      const Eigen::Vector3f o(static_cast<float>(c.x()), static_cast<float>(c.y()),
                              static_cast<float>(top));
      const engine::RayHit h = out.caster->cast(o, down, reach);
      out.truth->set(
          ix, iy,
          h.target == engine::kNoTarget ? GridMap::kUnknown : static_cast<float>(top - h.range));
    }
  return out;
}

}  // namespace hapsim::scenarios
