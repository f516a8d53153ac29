// ConvexSolid: which meshes it takes (closed and convex only) and its ray answers.

#include "engine/convex_solid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hapsim::engine {
namespace {

using Tris = std::vector<std::array<uint32_t, 3>>;
constexpr float kInf = std::numeric_limits<float>::infinity();

// the unit cube [0, 1]^3 with its 12 triangles, wound either way
std::vector<Eigen::Vector3d> cubeVertices() {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  return v;
}
Tris cubeTriangles() {
  return {{0, 1, 3}, {0, 3, 2}, {4, 7, 5}, {4, 6, 7}, {0, 5, 1}, {0, 4, 5},
          {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
}

// the first hit of one ray
float hit(const ConvexSolid& s, const Eigen::Vector3d& origin, const Eigen::Vector3f& dir,
          float t_max = 100.0f) {
  std::array<float, ConvexSolid::kMaxPlanes> offsets;
  s.offsets(origin, offsets.data());
  return s.firstHit(offsets.data(), dir.normalized(), t_max);
}

TEST(ConvexSolid, TakesACubeAndMergesItsCoplanarTriangles) {
  const auto cube = ConvexSolid::fromMesh(cubeVertices(), cubeTriangles());
  ASSERT_TRUE(cube);
  EXPECT_EQ(cube->planes(), 6);
}

TEST(ConvexSolid, RaysFromOutsideInsideAndPast) {
  const auto cube = ConvexSolid::fromMesh(cubeVertices(), cubeTriangles());
  ASSERT_TRUE(cube);
  EXPECT_FLOAT_EQ(hit(*cube, {-2, 0.5, 0.5}, {1, 0, 0}), 2.0f);              // front face
  EXPECT_NEAR(hit(*cube, {-1, -1, 0.5}, {1, 1, 0}), std::sqrt(2.0f), 1e-6);  // a corner edge
  EXPECT_FLOAT_EQ(hit(*cube, {0.5, 0.5, 0.5}, {0, 0, 1}), 0.5f);  // from inside: where it leaves
  EXPECT_EQ(hit(*cube, {-2, 0.5, 1.5}, {1, 0, 0}), kInf);         // passes above
  EXPECT_EQ(hit(*cube, {-2, 0.5, 0.5}, {-1, 0, 0}), kInf);        // points away
  EXPECT_EQ(hit(*cube, {-2, 0.5, 0.5}, {1, 0, 0}, 1.5f), kInf);   // ends before the cube
  EXPECT_EQ(hit(*cube, {0.5, -1, 0.5}, {1, 0, 0}), kInf);         // parallel, beside a face
  // along a face, exactly on its plane: a seam a triangle pair could let through
  EXPECT_FLOAT_EQ(hit(*cube, {-1, 0, 0.5}, {1, 0, 0}), 1.0f);
}

TEST(ConvexSolid, WeldsSplitVertices) {
  // every triangle with vertices of its own, as a glTF with per-face normals has them
  std::vector<Eigen::Vector3d> v;
  Tris t;
  const auto corners = cubeVertices();
  for (const auto& tri : cubeTriangles()) {
    const auto base = static_cast<uint32_t>(v.size());
    for (uint32_t k : tri) v.push_back(corners[k]);
    t.push_back({base, base + 1, base + 2});
  }
  const auto cube = ConvexSolid::fromMesh(v, t);
  ASSERT_TRUE(cube);
  EXPECT_EQ(cube->planes(), 6);
}

TEST(ConvexSolid, RefusesOpenFlatAndDentedMeshes) {
  Tris open = cubeTriangles();
  open.pop_back();
  open.pop_back();  // no x = 1 face
  EXPECT_FALSE(ConvexSolid::fromMesh(cubeVertices(), open));
  const std::vector<Eigen::Vector3d> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_FALSE(ConvexSolid::fromMesh(square, {{0, 1, 2}, {0, 2, 3}}));
  std::vector<Eigen::Vector3d> dented = cubeVertices();
  dented[7] = {0.6, 0.6, 0.6};  // the top corner pushed in
  EXPECT_FALSE(ConvexSolid::fromMesh(dented, cubeTriangles()));
  std::vector<Eigen::Vector3d> bad_index = cubeVertices();
  Tris out_of_range = cubeTriangles();
  out_of_range[0][0] = 99;
  EXPECT_FALSE(ConvexSolid::fromMesh(bad_index, out_of_range));
}

TEST(ConvexSolid, LeavesManyFacedSolidsToEmbree) {
  // a prism with n sides has n + 2 face planes
  const auto prism = [](int sides) {
    std::vector<Eigen::Vector3d> v;
    Tris t;
    for (int i = 0; i < sides; ++i) {
      const double a = 2 * M_PI * i / sides;
      v.emplace_back(std::cos(a), std::sin(a), 0);
      v.emplace_back(std::cos(a), std::sin(a), 1);
    }
    const auto n = static_cast<uint32_t>(sides);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a0 = 2 * i, a1 = a0 + 1, b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
      t.push_back({a0, b0, b1});
      t.push_back({a0, b1, a1});
      if (i > 0 && i + 1 < n) {  // caps as fans from vertex 0
        t.push_back({0, b0, a0});
        t.push_back({1, a1, b1});
      }
    }
    return ConvexSolid::fromMesh(v, t);
  };
  ASSERT_TRUE(prism(ConvexSolid::kMaxPlanes - 2));
  EXPECT_EQ(prism(ConvexSolid::kMaxPlanes - 2)->planes(), ConvexSolid::kMaxPlanes);
  EXPECT_FALSE(prism(ConvexSolid::kMaxPlanes - 1));
}

}  // namespace
}  // namespace hapsim::engine
