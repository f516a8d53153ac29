#pragma once
// Small worlds for the LiDAR and elevation-map tests: grid terrains from a height function, a
// prism "tree", and the shipped assets.

#include <cmath>
#include <functional>
#include <string>

#include "engine/terrain.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"

namespace hapsim::test {

/// A square grid terrain of side `size` m centred on the origin with heights z(x, y).
inline engine::Terrain gridTerrain(double size, double res,
                                   const std::function<double(double, double)>& z) {
  engine::HeightGrid g;
  g.nx = g.ny = static_cast<int>(std::lround(size / res)) + 1;
  g.dx = g.dy = res;
  g.origin = {-0.5 * size, -0.5 * size};
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      g.z.push_back(static_cast<float>(z(g.origin.x() + ix * res, g.origin.y() + iy * res)));
  engine::Terrain t;
  t.source = "test grid";
  t.ground = engine::gridMesh(g);
  t.grid = g;
  return t;
}

/// A vertical n-sided prism of `radius` m from z0 to z1 (m) at (x, y): a tree trunk.
inline engine::Obstacle prism(double x, double y, double radius, double z0, double z1,
                              int sides = 16) {
  engine::Obstacle ob;
  ob.name = "tree_test";
  auto& m = ob.mesh;
  for (int i = 0; i < sides; ++i) {
    const double a = 2.0 * M_PI * i / sides;
    const float cx = static_cast<float>(radius * std::cos(a)),
                cy = static_cast<float>(radius * std::sin(a));
    m.vertices.emplace_back(cx, cy, static_cast<float>(z0));
    m.vertices.emplace_back(cx, cy, static_cast<float>(z1));
  }
  m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(z0));  // cap centres
  m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(z1));
  const uint32_t bottom = 2 * sides, top = 2 * sides + 1;
  for (int i = 0; i < sides; ++i) {
    const uint32_t a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % sides), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({bottom, b0, a0});
    m.triangles.push_back({top, a1, b1});
  }
  ob.pose = Eigen::Translation3d(x, y, 0.0) * Eigen::Isometry3d::Identity();
  return ob;
}

/// generateTerrain's flat square of side `size` m at z = 0.
inline engine::Terrain flatTerrain(double size) {
  engine::TerrainGenOptions o;
  o.kind = "flat";
  o.size = size;
  return engine::generateTerrain(o);
}

/// generateTerrain's ramp: incline of `angle_deg` from x = 0 to 10 m, `width` m wide.
inline engine::Terrain rampTerrain(double angle_deg, double width) {
  engine::TerrainGenOptions o;
  o.kind = "ramp";
  o.angle_deg = angle_deg;
  o.width = width;
  return engine::generateTerrain(o);
}

/// Path of a shipped asset (assets/...).
inline std::string assetFile(const std::string& relative) {
  return std::string(HAPSIM_SOURCE_DIR) + "/assets/" + relative;
}

}  // namespace hapsim::test
