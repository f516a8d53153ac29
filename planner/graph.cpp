#include "planner/graph.h"

#include <algorithm>
#include <cassert>
#include <functional>
#include <limits>

namespace hapsim::planner {

HistoryGraph::HistoryGraph(double index_cell) : index_(index_cell) {}

void HistoryGraph::clear() {
  vertices_.clear();
  edges_.clear();
  index_.clear();
}

VertexId HistoryGraph::addVertex(const Eigen::Vector2d& p, float z, VertexKind kind, NodeRef tree) {
  const auto v = static_cast<VertexId>(vertices_.size());
  GraphVertex gv;
  gv.p = p.cast<float>();
  gv.z = z;
  gv.kind = kind;
  gv.tree = tree;
  vertices_.push_back(gv);
  index_.insert(v, gv.p);
  return v;
}

bool HistoryGraph::hasEdge(VertexId a, VertexId b) const {
  bool found = false;
  forEachNeighbor(a, [&](VertexId u, float) { found = found || u == b; });
  return found;
}

bool HistoryGraph::addEdge(VertexId a, VertexId b) {
  if (a == b || hasEdge(a, b)) return false;
  const auto e = static_cast<std::uint32_t>(edges_.size());
  GraphEdge ed;
  ed.a = a;
  ed.b = b;
  ed.length = (vertices_[a].p - vertices_[b].p).norm();
  ed.next_a = vertices_[a].first_edge;
  ed.next_b = vertices_[b].first_edge;
  edges_.push_back(ed);
  vertices_[a].first_edge = e;
  vertices_[b].first_edge = e;
  return true;
}

VertexId HistoryGraph::nearestWithin(const Eigen::Vector2d& p, double r) const {
  VertexId best = kNoVertex;
  double best2 = std::numeric_limits<double>::infinity();
  index_.forEachWithin(p, r, [&](std::uint32_t v, double d2) {
    if (d2 < best2 || (d2 == best2 && v < best)) best2 = d2, best = v;
  });
  return best;
}

void HistoryGraph::shortestFrom(VertexId s, std::vector<float>& dist,
                                std::vector<VertexId>& prev) const {
  shortestFromMany({{0.0f, s}}, dist, prev);
}

void HistoryGraph::shortestFromMany(const std::vector<std::pair<float, VertexId>>& sources,
                                    std::vector<float>& dist, std::vector<VertexId>& prev) const {
  const std::size_t n = vertices_.size();
  dist.assign(n, std::numeric_limits<float>::infinity());
  prev.assign(n, kNoVertex);
  heap_.clear();
  const auto cmp = std::greater<std::pair<float, VertexId>>();  // min-heap, ties by id
  for (const auto& [d0, s] : sources) {
    if (s >= n || d0 >= dist[s]) continue;
    dist[s] = d0;
    heap_.push_back({d0, s});
    std::push_heap(heap_.begin(), heap_.end(), cmp);
  }
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    // plain names, not a structured binding: clang 14 (the fuzz build) cannot capture those
    const float d = heap_.back().first;
    const VertexId v = heap_.back().second;
    heap_.pop_back();
    if (d > dist[v]) continue;
    forEachNeighbor(v, [&](VertexId u, float len) {
      const float nd = d + len;
      if (nd < dist[u]) {
        dist[u] = nd;
        prev[u] = v;
        heap_.push_back({nd, u});
        std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    });
  }
}

std::vector<VertexId> HistoryGraph::shortestPath(VertexId s, VertexId t) const {
  const std::size_t n = vertices_.size();
  std::vector<VertexId> path;
  if (s >= n || t >= n) return path;
  g_.assign(n, std::numeric_limits<float>::infinity());
  prev_.assign(n, kNoVertex);
  heap_.clear();
  const Eigen::Vector2f goal = vertices_[t].p;
  auto h = [&](VertexId v) { return (vertices_[v].p - goal).norm(); };
  g_[s] = 0.0f;
  heap_.push_back({h(s), s});
  const auto cmp = std::greater<std::pair<float, VertexId>>();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const float f = heap_.back().first;
    const VertexId v = heap_.back().second;
    heap_.pop_back();
    if (v == t) break;
    if (f > g_[v] + h(v) + 1e-6f) continue;  // stale entry
    forEachNeighbor(v, [&](VertexId u, float len) {
      const float ng = g_[v] + len;
      if (ng < g_[u]) {
        g_[u] = ng;
        prev_[u] = v;
        heap_.push_back({ng + h(u), u});
        std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    });
  }
  if (s != t && prev_[t] == kNoVertex) return path;
  for (VertexId v = t; v != kNoVertex; v = prev_[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

std::size_t HistoryGraph::bytes() const {
  return vertices_.capacity() * sizeof(GraphVertex) + edges_.capacity() * sizeof(GraphEdge) +
         index_.bytes() + g_.capacity() * sizeof(float) + prev_.capacity() * sizeof(VertexId) +
         heap_.capacity() * sizeof(std::pair<float, VertexId>);
}

}  // namespace hapsim::planner
