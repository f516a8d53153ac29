#pragma once
// planner::HistoryGraph: the persistent global graph (§IV-B). Vertices come from the tree
// (candidate targets V_F, old roots V_R, branch waypoints V_W); undirected edges join nearby
// vertices that passed the feasibility check while the map covered them. Never pruned.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "planner/spatial_hash.h"
#include "planner/tree.h"

namespace hapsim::planner {

using VertexId = std::uint32_t;
inline constexpr VertexId kNoVertex = 0xFFFFFFFFu;

/// Where a vertex came from.
enum class VertexKind : std::uint8_t { root, frontier, waypoint };

/// One graph vertex.
struct GraphVertex {
  Eigen::Vector2f p = Eigen::Vector2f::Zero();  ///< position (m)
  float z = 0.0f;                               ///< ground height (m), NaN if unknown
  float nabla_max = 0.0f;  ///< ∇_max while it was a candidate (frontier vertices)
  NodeRef tree;            ///< the tree node it was made from (may be gone)
  std::uint32_t first_edge = 0xFFFFFFFFu;
  VertexKind kind = VertexKind::waypoint;
  std::uint8_t flags = 0;  ///< kFrontier | kVisited
};

/// One undirected edge, threaded on both endpoints' adjacency lists.
struct GraphEdge {
  VertexId a = kNoVertex, b = kNoVertex;
  float length = 0.0f;  ///< planar length (m), the shortest-path cost
  std::uint32_t next_a = 0xFFFFFFFFu, next_b = 0xFFFFFFFFu;
};

class HistoryGraph {
 public:
  static constexpr std::uint8_t kFrontier = 1, kVisited = 2;
  static constexpr std::uint32_t kNoEdge = 0xFFFFFFFFu;

  /// `index_cell`: spatial index cell (m), about the edge radius.
  explicit HistoryGraph(double index_cell = 2.0);

  VertexId addVertex(const Eigen::Vector2d& p, float z, VertexKind kind, NodeRef tree = {});
  /// Adds edge a-b unless it exists or a == b; returns true if added.
  bool addEdge(VertexId a, VertexId b);
  bool hasEdge(VertexId a, VertexId b) const;
  /// Nearest vertex within r (m) of p, or kNoVertex.
  VertexId nearestWithin(const Eigen::Vector2d& p, double r) const;
  /// Calls f(vertex, squared distance) for vertices within r of p.
  template <class F>
  void forEachWithin(const Eigen::Vector2d& p, double r, F&& f) const {
    index_.forEachWithin(p, r, f);
  }
  /// Calls f(neighbour, edge length) for each edge of v.
  template <class F>
  void forEachNeighbor(VertexId v, F&& f) const {
    for (std::uint32_t e = vertices_[v].first_edge; e != kNoEdge;) {
      const GraphEdge& ed = edges_[e];
      const bool at_a = ed.a == v;
      f(at_a ? ed.b : ed.a, ed.length);
      e = at_a ? ed.next_a : ed.next_b;
    }
  }

  /// Dijkstra from s: dist[v] (m, +inf if unreachable) and prev[v] (kNoVertex at s / unreached).
  /// Ties are broken by vertex id, so the result is deterministic.
  void shortestFrom(VertexId s, std::vector<float>& dist, std::vector<VertexId>& prev) const;
  /// Dijkstra from several sources at once, each with a starting cost (m): the robot may join the
  /// graph at any of its nearby vertices. prev[v] is kNoVertex at the sources.
  void shortestFromMany(const std::vector<std::pair<float, VertexId>>& sources,
                        std::vector<float>& dist, std::vector<VertexId>& prev) const;
  /// A* with the planar distance heuristic: vertices s..t, empty if t is unreachable.
  std::vector<VertexId> shortestPath(VertexId s, VertexId t) const;

  const GraphVertex& vertex(VertexId v) const { return vertices_[v]; }
  GraphVertex& mutableVertex(VertexId v) { return vertices_[v]; }
  Eigen::Vector2d pos(VertexId v) const { return vertices_[v].p.cast<double>(); }
  std::size_t vertexCount() const { return vertices_.size(); }
  std::size_t edgeCount() const { return edges_.size(); }
  const std::vector<GraphEdge>& edges() const { return edges_; }
  void clear();

  /// Heap bytes held (vertices, edges, index; the search scratch is counted too).
  std::size_t bytes() const;

 private:
  std::vector<GraphVertex> vertices_;
  std::vector<GraphEdge> edges_;
  SpatialHash index_;
  // search scratch, reused between queries
  mutable std::vector<float> g_;
  mutable std::vector<VertexId> prev_;
  mutable std::vector<std::pair<float, VertexId>> heap_;
};

}  // namespace hapsim::planner
