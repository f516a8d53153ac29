// Terrains made from terrains: a crop keeps the cells, triangles and obstacles that meet its box,
// and a vertical exaggeration scales heights about the lowest ground point, obstacles riding on
// the ground.

#include "engine/terrain_edit.h"

#include <gtest/gtest.h>

#include "engine/terrain_io.h"
#include "engine/terrain_stats.h"

using namespace hapsim::engine;

namespace {

// a 11 x 6 grid of 1 m cells from (-5, 0), z = x + 10 y
Terrain gridTerrain() {
  HeightGrid g;
  g.nx = 11;
  g.ny = 6;
  g.dx = g.dy = 1.0;
  g.origin = {-5, 0};
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) g.z.push_back(static_cast<float>((ix - 5) + 10 * iy));
  Terrain t;
  t.source = "grid";
  t.friction = 0.7;
  t.ground = gridMesh(g);
  t.grid = std::move(g);
  return t;
}

// a unit box whose lowest vertex is at z = `z`, centred at (x, y)
Obstacle box(double x, double y, double z) {
  Obstacle o;
  o.name = "box";
  for (float dz : {0.0f, 1.0f})
    for (float dy : {-0.5f, 0.5f})
      for (float dx : {-0.5f, 0.5f}) o.mesh.vertices.emplace_back(dx, dy, dz);
  o.pose.translation() = Eigen::Vector3d(x, y, z);
  return o;
}

TEST(TerrainEdit, CropOfAGridIsTheSubGridCoveringTheBox) {
  Terrain t = gridTerrain();
  t.obstacles = {box(0, 2, 1), box(4.5, 4.5, 0)};
  const Terrain c =
      cropTerrain(t, Eigen::AlignedBox2d(Eigen::Vector2d(-1.5, 1.2), Eigen::Vector2d(0.5, 2.5)));
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.source, "grid");
  EXPECT_EQ(c.friction, 0.7);
  // samples -2 .. 1 in x, 1 .. 3 in y: every cell that meets the box
  EXPECT_EQ(c.grid->nx, 4);
  EXPECT_EQ(c.grid->ny, 3);
  EXPECT_EQ(c.grid->origin, Eigen::Vector2d(-2, 1));
  for (int iy = 0; iy < c.grid->ny; ++iy)
    for (int ix = 0; ix < c.grid->nx; ++ix)
      EXPECT_EQ(c.grid->at(ix, iy), t.grid->at(ix + 3, iy + 1)) << ix << "," << iy;
  EXPECT_EQ(c.ground.vertices.size(), 12u);
  // the box at (0, 2) meets the crop, the one at (4.5, 4.5) does not
  ASSERT_EQ(c.obstacles.size(), 1u);
  EXPECT_EQ(c.obstacles[0].pose.translation().x(), 0.0);
}

TEST(TerrainEdit, CropOfAGridKeepsAtLeastOneCell) {
  const Terrain t = gridTerrain();
  // a box outside the grid still gives its nearest cell
  const Terrain c =
      cropTerrain(t, Eigen::AlignedBox2d(Eigen::Vector2d(20, 20), Eigen::Vector2d(21, 21)));
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.grid->nx, 2);
  EXPECT_EQ(c.grid->ny, 2);
}

TEST(TerrainEdit, CropOfAMeshKeepsTheTrianglesMeetingTheBox) {
  Terrain t;
  t.ground.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {10, 10, 1}, {11, 10, 1}, {10, 11, 1}};
  t.ground.triangles = {{0, 1, 2}, {3, 4, 5}};
  const Terrain c =
      cropTerrain(t, Eigen::AlignedBox2d(Eigen::Vector2d(9.5, 9.5), Eigen::Vector2d(10.2, 10.2)));
  EXPECT_FALSE(c.grid);
  ASSERT_EQ(c.ground.triangles.size(), 1u);
  ASSERT_EQ(c.ground.vertices.size(), 3u);  // only the kept triangle's, renumbered
  EXPECT_EQ(c.ground.triangles[0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(c.ground.vertices[0], Eigen::Vector3f(10, 10, 1));
}

TEST(TerrainEdit, ScaleHeightsAboutTheLowestGroundPoint) {
  Terrain t = gridTerrain();
  t.obstacles = {box(0, 2, 25)};  // resting on the ground at z = 25 under its lowest point
  const Terrain same = t;
  scaleHeights(t, 1.0);
  EXPECT_EQ(t.grid->z, same.grid->z);

  scaleHeights(t, 2.0);
  const double z0 = -5;  // the lowest ground point
  for (size_t i = 0; i < t.grid->z.size(); ++i)
    EXPECT_FLOAT_EQ(t.grid->z[i], static_cast<float>(z0 + 2 * (same.grid->z[i] - z0)));
  for (size_t i = 0; i < t.ground.vertices.size(); ++i)
    EXPECT_FLOAT_EQ(t.ground.vertices[i].z(),
                    static_cast<float>(z0 + 2 * (same.ground.vertices[i].z() - z0)));
  EXPECT_EQ(terrainStats(t).z_min, z0);
  // the obstacle keeps its shape and moves up with the ground: 25 -> -5 + 2 * 30 = 55
  EXPECT_EQ(t.obstacles[0].mesh.vertices, same.obstacles[0].mesh.vertices);
  EXPECT_DOUBLE_EQ(t.obstacles[0].pose.translation().z(), 55.0);
  EXPECT_DOUBLE_EQ(t.obstacles[0].pose.translation().x(), 0.0);
}

}  // namespace
