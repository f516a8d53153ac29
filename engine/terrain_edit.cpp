#include "engine/terrain_edit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "engine/terrain_io.h"
#include "engine/terrain_stats.h"

namespace hapsim::engine {

Terrain cropTerrain(const Terrain& t, const Eigen::AlignedBox2d& box) {
  Terrain out;
  out.source = t.source;
  out.friction = t.friction;
  if (t.grid) {
    const HeightGrid& g = *t.grid;
    auto lo = [](double v, double o, double d, int n) {
      return std::clamp(static_cast<int>(std::floor((v - o) / d)), 0, n - 2);
    };
    auto hi = [](double v, double o, double d, int n) {
      return std::clamp(static_cast<int>(std::ceil((v - o) / d)), 1, n - 1);
    };
    const int x0 = lo(box.min().x(), g.origin.x(), g.dx, g.nx),
              x1 = std::max(x0 + 1, hi(box.max().x(), g.origin.x(), g.dx, g.nx));
    const int y0 = lo(box.min().y(), g.origin.y(), g.dy, g.ny),
              y1 = std::max(y0 + 1, hi(box.max().y(), g.origin.y(), g.dy, g.ny));
    HeightGrid c;
    c.nx = x1 - x0 + 1;
    c.ny = y1 - y0 + 1;
    c.dx = g.dx;
    c.dy = g.dy;
    c.origin = g.origin + Eigen::Vector2d(x0 * g.dx, y0 * g.dy);
    c.z.reserve(static_cast<size_t>(c.nx) * c.ny);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) c.z.push_back(g.at(ix, iy));
    out.ground = gridMesh(c);
    out.grid = std::move(c);
  } else {
    const TriangleMesh& m = t.ground;
    std::vector<uint32_t> remap(m.vertices.size(), UINT32_MAX);
    for (const auto& tri : m.triangles) {
      Eigen::AlignedBox2d tb;
      for (uint32_t i : tri) tb.extend(m.vertices[i].head<2>().cast<double>());
      if (!tb.intersects(box)) continue;
      std::array<uint32_t, 3> nt{};
      for (int k = 0; k < 3; ++k) {
        uint32_t& r = remap[tri[k]];
        if (r == UINT32_MAX) {
          r = static_cast<uint32_t>(out.ground.vertices.size());
          out.ground.vertices.push_back(m.vertices[tri[k]]);
        }
        nt[k] = r;
      }
      out.ground.triangles.push_back(nt);
    }
  }
  for (const Obstacle& o : t.obstacles) {
    Eigen::AlignedBox2d ob;
    for (const auto& v : o.mesh.vertices) ob.extend((o.pose * v.cast<double>()).head<2>());
    if (ob.intersects(box)) out.obstacles.push_back(o);
  }
  return out;
}

void scaleHeights(Terrain& t, double k) {
  if (k == 1.0) return;
  const TerrainStats st = terrainStats(t);
  const double z0 = st.z_min;
  auto scaled = [&](double z) { return static_cast<float>(z0 + (z - z0) * k); };
  for (auto& v : t.ground.vertices) v.z() = scaled(v.z());
  if (t.grid)
    for (float& z : t.grid->z) z = scaled(z);
  for (Obstacle& o : t.obstacles) {
    double low = std::numeric_limits<double>::infinity();
    for (const auto& v : o.mesh.vertices) low = std::min(low, (o.pose * v.cast<double>()).z());
    if (!std::isfinite(low)) continue;
    o.pose.translation().z() += scaled(low) - low;
  }
}

}  // namespace hapsim::engine
