#include "engine/convex_solid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace hapsim::engine {
namespace {

// tolerances, relative to the mesh's bounding-box diagonal
constexpr double kConvexTolerance = 1e-5;  // a vertex this far in front of a face still counts
constexpr double kDegenerateArea = 1e-12;  // (squared diagonal) a triangle smaller is skipped
constexpr double kSameNormal = 1e-6;       // normals this close (unit vectors) may merge
constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

std::optional<ConvexSolid> ConvexSolid::fromMesh(
    const std::vector<Eigen::Vector3d>& vertices,
    const std::vector<std::array<uint32_t, 3>>& triangles) {
  if (vertices.size() < 4 || triangles.size() < 4) return std::nullopt;
  Eigen::Vector3d lo = vertices[0], hi = vertices[0], centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : vertices) {
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    centroid += v;
  }
  centroid /= static_cast<double>(vertices.size());
  const double size = (hi - lo).norm();
  if (!(size > 0) || !std::isfinite(size)) return std::nullopt;
  const double tol = kConvexTolerance * size;

  // weld equal positions, so a mesh split for normals or UVs still closes
  std::map<std::array<double, 3>, uint32_t> weld;
  std::vector<uint32_t> id(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i)
    id[i] = weld.emplace(std::array<double, 3>{vertices[i].x(), vertices[i].y(), vertices[i].z()},
                         static_cast<uint32_t>(weld.size()))
                .first->second;

  ConvexSolid s;
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : triangles) {
    if (t[0] >= vertices.size() || t[1] >= vertices.size() || t[2] >= vertices.size())
      return std::nullopt;
    const Eigen::Vector3d &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() <= kDegenerateArea * size * size) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = id[t[k]], v = id[t[(k + 1) % 3]];
      ++edges[{std::min(u, v), std::max(u, v)}];
    }
    n.normalize();
    double d = n.dot(a);
    if (n.dot(centroid) > d) n = -n, d = -d;                // outward, whatever the winding
    if (!(n.dot(centroid) < d - tol)) return std::nullopt;  // flat or inside out
    for (const Eigen::Vector3d& v : vertices)
      if (n.dot(v) > d + tol) return std::nullopt;  // a vertex in front of the face: not convex
    bool merged = false;
    for (size_t k = 0; k < s.n_.size() && !merged; ++k)
      merged = (s.n_[k] - n).norm() <= kSameNormal && std::abs(s.d_[k] - d) <= tol;
    if (merged) continue;
    if (s.n_.size() == kMaxPlanes) return std::nullopt;
    s.n_.push_back(n);
    s.d_.push_back(d);
    s.nx_.push_back(static_cast<float>(n.x()));
    s.ny_.push_back(static_cast<float>(n.y()));
    s.nz_.push_back(static_cast<float>(n.z()));
  }
  if (edges.empty() || s.n_.size() < 4) return std::nullopt;
  for (const auto& [edge, count] : edges)
    if (count != 2) return std::nullopt;  // open, or more than two faces on an edge
  return s;
}

void ConvexSolid::offsets(const Eigen::Vector3d& origin, float* out) const {
  for (size_t k = 0; k < d_.size(); ++k) out[k] = static_cast<float>(d_[k] - n_[k].dot(origin));
}

float ConvexSolid::firstHit(const float* offsets, const Eigen::Vector3f& dir, float t_max) const {
  // the line origin + t dir is inside plane k for t on one side of offsets[k] / (n_k . dir)
  float enter = -kInf, exit = kInf;
  bool outside = false;  // parallel to a plane it lies in front of
  const int n = planes();
  for (int k = 0; k < n; ++k) {
    const float den = nx_[k] * dir.x() + ny_[k] * dir.y() + nz_[k] * dir.z();
    const float t = offsets[k] / den;
    if (den > 0) exit = std::min(exit, t);
    if (den < 0) enter = std::max(enter, t);
    outside |= den == 0 && offsets[k] < 0;
  }
  if (outside || !(enter <= exit)) return kInf;
  const float t = enter > 0 ? enter : exit;  // from inside, the ray meets the far side
  return t >= 0 && t <= t_max ? t : kInf;
}

}  // namespace hapsim::engine
