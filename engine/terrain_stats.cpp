#include "engine/terrain_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/stats.h"
#include "core/units.h"

namespace hapsim::engine {

TerrainStats terrainStats(const Terrain& t) {
  TerrainStats s;
  const auto& m = t.ground;
  s.vertices = static_cast<long>(m.vertices.size());
  s.triangles = static_cast<long>(m.triangles.size());
  s.dropped_degenerate = t.dropped_degenerate;
  s.obstacles = static_cast<int>(t.obstacles.size());
  for (const auto& ob : t.obstacles)
    s.obstacle_triangles += static_cast<long>(ob.mesh.triangles.size());
  if (t.grid) {
    s.grid = true;
    s.grid_nx = t.grid->nx;
    s.grid_ny = t.grid->ny;
    s.grid_dx = t.grid->dx;
    s.grid_dy = t.grid->dy;
  }
  if (m.vertices.empty()) return s;

  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v.cast<double>());
  s.min_xy = box.min().head<2>();
  s.max_xy = box.max().head<2>();
  s.z_min = box.min().z();
  s.z_max = box.max().z();

  // (slope deg, area m^2) per triangle
  std::vector<std::pair<double, double>> slopes;
  slopes.reserve(m.triangles.size());
  double weighted_sum = 0;
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3d a = m.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d n =
        (m.vertices[tri[1]].cast<double>() - a).cross(m.vertices[tri[2]].cast<double>() - a);
    const double len = n.norm();
    if (len <= 0) continue;
    const double slope = radToDeg(std::acos(std::min(1.0, std::abs(n.z()) / len)));
    const double area = 0.5 * len;
    slopes.emplace_back(slope, area);
    s.area_m2 += area;
    weighted_sum += slope * area;
    s.slope_max_deg = std::max(s.slope_max_deg, slope);
  }
  if (s.area_m2 <= 0) return s;
  std::sort(slopes.begin(), slopes.end());
  s.slope_mean_deg = weighted_sum / s.area_m2;
  s.slope_median_deg = weightedQuantile(slopes, s.area_m2, 0.5);
  s.slope_p95_deg = weightedQuantile(slopes, s.area_m2, 0.95);
  return s;
}

}  // namespace hapsim::engine
