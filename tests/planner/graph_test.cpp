// History graph: edges, shortest paths, the spatial hash behind it.
#include "planner/graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "planner/spatial_hash.h"

namespace hapsim::planner {
namespace {

TEST(HistoryGraph, ShortestPathOnAHandMadeGraph) {
  //  3 --- 2
  //  |     |        0-1-2 costs 2, 0-3-2 costs 2, the detour 0-4-2 costs 2 sqrt 5
  //  0 --- 1   4
  HistoryGraph g(2.0);
  const VertexId v0 = g.addVertex({0, 0}, 0, VertexKind::root);
  const VertexId v1 = g.addVertex({1, 0}, 0, VertexKind::waypoint);
  const VertexId v2 = g.addVertex({1, 1}, 0, VertexKind::frontier);
  const VertexId v3 = g.addVertex({0, 1}, 0, VertexKind::waypoint);
  const VertexId v4 = g.addVertex({2, -1}, 0, VertexKind::waypoint);
  const VertexId v5 = g.addVertex({5, 5}, 0, VertexKind::frontier);  // isolated
  EXPECT_TRUE(g.addEdge(v0, v1));
  EXPECT_TRUE(g.addEdge(v1, v2));
  EXPECT_TRUE(g.addEdge(v0, v3));
  EXPECT_TRUE(g.addEdge(v3, v2));
  EXPECT_TRUE(g.addEdge(v0, v4));
  EXPECT_TRUE(g.addEdge(v4, v2));
  EXPECT_FALSE(g.addEdge(v1, v0));  // already there
  EXPECT_FALSE(g.addEdge(v2, v2));
  EXPECT_EQ(g.edgeCount(), 6u);

  const std::vector<VertexId> path = g.shortestPath(v0, v2);
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(path.front(), v0);
  EXPECT_EQ(path.back(), v2);
  EXPECT_TRUE(path[1] == v1 || path[1] == v3);  // equal cost
  EXPECT_TRUE(g.shortestPath(v0, v5).empty());
  EXPECT_EQ(g.shortestPath(v2, v2), std::vector<VertexId>{v2});

  std::vector<float> dist;
  std::vector<VertexId> prev;
  g.shortestFrom(v0, dist, prev);
  EXPECT_FLOAT_EQ(dist[v2], 2.0f);
  EXPECT_NEAR(dist[v4], std::sqrt(5.0f), 1e-6);
  EXPECT_TRUE(std::isinf(dist[v5]));
  // joining at v4 with a head start of 0.1 m beats v0's 2 m route only for v4 itself
  g.shortestFromMany({{0.1f, v4}, {0.0f, v0}}, dist, prev);
  EXPECT_FLOAT_EQ(dist[v4], 0.1f);
  EXPECT_FLOAT_EQ(dist[v2], 2.0f);
  EXPECT_EQ(g.nearestWithin({0.9f, 0.1f}, 0.5), v1);
  EXPECT_EQ(g.nearestWithin({3.0, 3.0}, 0.5), kNoVertex);
  EXPECT_GT(g.bytes(), 6 * sizeof(GraphVertex));
}

TEST(SpatialHash, MatchesBruteForceAndGrows) {
  SpatialHash h(1.0, 4);  // a tiny table: the world wraps many times and it must grow
  Rng rng(3);
  std::vector<Eigen::Vector2f> pts;
  for (std::uint32_t i = 0; i < 500; ++i) {
    pts.push_back(
        {static_cast<float>(rng.uniform(-40, 40)), static_cast<float>(rng.uniform(-40, 40))});
    h.insert(i, pts.back());
  }
  for (std::uint32_t i = 0; i < 500; i += 3) h.remove(i);
  EXPECT_EQ(h.size(), 500u - 167u);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d c(rng.uniform(-45, 45), rng.uniform(-45, 45));
    std::uint32_t best = SpatialHash::kNone;
    double best2 = 1e300;
    int within = 0;
    for (std::uint32_t i = 0; i < 500; ++i) {
      if (i % 3 == 0) continue;
      const double d2 = (pts[i].cast<double>() - c).squaredNorm();
      if (d2 < best2) best2 = d2, best = i;
      within += d2 <= 4.0;
    }
    EXPECT_EQ(h.nearest(c), best);
    int got = 0;
    h.forEachWithin(c, 2.0, [&](std::uint32_t, double) { ++got; });
    EXPECT_EQ(got, within);
  }
}

}  // namespace
}  // namespace hapsim::planner
