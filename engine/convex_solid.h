#pragma once
// ConvexSolid: a closed convex mesh as the planes of its faces, for fast exact ray tests.
//
// A ray meets a convex solid where it is inside every face plane at once, so its first hit is
// the last plane it enters (Kay and Kajiya's slabs, with a plane per face instead of per axis).
// For the forest's 36-triangle trunks that is a dozen dot products per ray against Embree's
// tree walk per obstacle, and it has no seams between triangles for a ray to slip through.
// The RayCaster uses it for every obstacle fromMesh() accepts and Embree for the rest.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace hapsim::engine {

class ConvexSolid {
 public:
  /// A solid with more faces (a fine sphere, say) is left to Embree, whose cost does not grow
  /// with the face count the way this test's does.
  static constexpr int kMaxPlanes = 32;

  /// The solid bounded by the mesh, or nullopt unless the mesh is closed (after welding equal
  /// positions, every edge is shared by exactly two non-degenerate triangles) and convex (every
  /// vertex lies behind every face's plane, within 1e-5 of the mesh's size) with at most
  /// kMaxPlanes distinct face planes.
  static std::optional<ConvexSolid> fromMesh(const std::vector<Eigen::Vector3d>& vertices,
                                             const std::vector<std::array<uint32_t, 3>>& triangles);

  /// Face planes after merging coplanar triangles.
  int planes() const { return static_cast<int>(d_.size()); }

  /// For rays from `origin`: out[k] = plane k's offset minus its normal . origin (>= 0 when the
  /// origin is behind plane k). Fill once per origin, then call firstHit() per ray.
  void offsets(const Eigen::Vector3d& origin, float* out) const;

  /// First surface along origin + t dir for t in [0, t_max], or +inf. `offsets` from offsets().
  /// From inside the solid that is where the ray leaves it (as a triangle test would find).
  float firstHit(const float* offsets, const Eigen::Vector3f& dir, float t_max) const;

 private:
  // outward unit normals (structure of arrays) and offsets: inside is n . x <= d for every plane
  std::vector<float> nx_, ny_, nz_;
  std::vector<double> d_;
  std::vector<Eigen::Vector3d> n_;  // the normals in double, for offsets()
};

}  // namespace hapsim::engine
