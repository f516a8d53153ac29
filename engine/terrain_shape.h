#pragma once
// TerrainCollision: a Terrain as static Bullet collision objects (docs/engine.md).
//
// - Ground that is a regular grid becomes a btHeightfieldTerrainShape (offset for its centred
//   height range, triangle winding flipped so faces point up, quad diagonal matching our
//   triangulation, ray accelerator built); any other ground a btBvhTriangleMeshShape, its
//   triangles in parts of 2^21 (the most Bullet's quantized BVH can number in one part).
// - Both get internal-edge info (btGenerateInternalEdgeInfo + CF_CUSTOM_MATERIAL_CALLBACK + the
//   process-wide gContactAddedCallback calling btAdjustInternalEdgeContacts), so bodies sliding
//   over shared triangle edges do not bump. Margins are 0; rolling friction 0.
// - Each obstacle is a static btBvhTriangleMeshShape (with internal-edge info) at its pose. Not a
//   convex hull even for convex meshes: Bullet's ray test on a hull is iterative and lands ~1 mm
//   off (and misses outright with kF_UseGjkConvexCastRaytest at margin 0); on triangles it is
//   exact.
// TerrainCollision copies what it needs: the Terrain may be destroyed after construction.

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "engine/terrain.h"

class btTriangleInfoMap;

namespace hapsim::engine {

/// How to build the collision objects.
struct TerrainCollisionOptions {
  bool force_mesh = false;     // ground as a BVH mesh even when it is a grid (benchmarks, tests)
  bool internal_edges = true;  // internal-edge correction (off only to measure what it fixes)
};

class TerrainCollision {
 public:
  explicit TerrainCollision(const Terrain& terrain, const TerrainCollisionOptions& opt = {});
  ~TerrainCollision();
  TerrainCollision(const TerrainCollision&) = delete;
  TerrainCollision& operator=(const TerrainCollision&) = delete;

  /// Adds the ground and obstacle bodies to `world` (as static objects).
  void addTo(btDynamicsWorld& world);
  /// Removes them again; call before the world or this object goes away.
  void removeFrom(btDynamicsWorld& world);

  /// True when the ground is a btHeightfieldTerrainShape.
  bool isHeightfield() const { return heightfield_; }
  /// The ground body.
  btRigidBody& ground();
  /// Number of obstacle bodies.
  int obstacleCount() const { return static_cast<int>(parts_.size()) - 1; }
  /// Every body: ground first, then obstacles in Terrain order.
  std::vector<btRigidBody*> bodies() const;

 private:
  struct Part;  // one body with its shape and the data the shape points into
  Part& addMeshPart(const TriangleMesh& mesh, bool internal_edges);
  Part& addHeightfield(const HeightGrid& grid, bool internal_edges);
  void makeBody(Part& part, const btTransform& pose, bool edge_callback);

  std::vector<std::unique_ptr<Part>> parts_;
  double friction_;
  bool heightfield_ = false;
};

/// Installs the process-wide contact-added callback that applies internal-edge correction
/// (TerrainCollision does this itself; safe to call again).
void installInternalEdgeCallback();

/// Height (m) of the ground (not obstacles) under (x, y): exact on the grid's triangles when the
/// ground is a grid, else the highest ground triangle a vertical line through (x, y) meets.
/// NaN where (x, y) is outside the ground.
double groundHeight(const Terrain& terrain, double x, double y);

}  // namespace hapsim::engine
