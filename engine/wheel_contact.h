#pragma once
// Analytic wheel-ground contact: a flat-tread cylinder against one ground triangle, without GJK.
//
// Bullet meets a cylinder and a heightfield or mesh triangle with GJK, one triangle at a time, and
// that is most of a step's cost for a wheeled vehicle (docs/performance.md). A wheel's contact
// with a triangle has a closed form: the cylinder's lowest line relative to the triangle's plane
// (the tread line, with its outer and inner ends) clipped to the triangle, or, where that line is
// not over the triangle, the deepest point of each triangle edge inside the tread. The contacts
// are those of the cylinder (the lever for tip-over is the outer tread edge) at about the cost of
// a sphere's. Cases without a closed form here (the wheel lying on its flat side against the
// triangle, an edge through the axle) go to Bullet's own algorithm.

#include <btBulletCollisionCommon.h>

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

namespace hapsim::engine {

/// A wheel: a cylinder of `radius` about `axis` (unit), `half_width` to each side of `center`.
struct WheelGeometry {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double radius = 0;
  double half_width = 0;
};

/// One contact: a point on the triangle, the normal from the triangle towards the wheel (unit) and
/// the signed distance along it (m, negative = penetration).
struct WheelContactPoint {
  Eigen::Vector3d on_ground = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0;
};

/// Result of wheelTriangleContacts(): `count` contacts within the threshold (0..2), or
/// `unsupported` when the pair needs the general algorithm.
struct WheelContacts {
  std::array<WheelContactPoint, 2> points;
  int count = 0;
  bool unsupported = false;
};

/// The contacts of `wheel` with triangle `tri` closer than `threshold` (m).
WheelContacts wheelTriangleContacts(const WheelGeometry& wheel,
                                    const std::array<Eigen::Vector3d, 3>& tri, double threshold);

/// A wheel's cylinder (half extents: radius, half width, radius; axis = local y) whose bounding
/// box is the cylinder's own, padded by the contact-breaking distance. Bullet boxes the
/// cylinder's local box, which as the wheel spins reaches up to sqrt(2) radii along x and z, and
/// the ground contact meets every triangle under it; a triangle outside this box is too far for
/// a contact point. For the analytic contact only: the box also orders the broadphase's pairs,
/// and with them the solver's rows, so under GJK it would change every run's last bits.
std::unique_ptr<btCylinderShape> makeTightWheelCylinder(const btVector3& half_extents);

/// Makes `dispatcher` meet a Y-axis btCylinderShape and a triangle (a heightfield's or a mesh's)
/// with wheelTriangleContacts() instead of GJK. With `walk_ground`, a cylinder and a whole
/// heightfield or triangle mesh meet in one algorithm that walks the triangles under the wheel
/// itself (Bullet's convex-concave algorithm creates, dispatches and frees one algorithm per
/// triangle, which cost as much as the contacts); the contacts are the same either way. `config`
/// provides the general algorithm for the unsupported cases. The returned create functions must
/// outlive the dispatcher's use of them.
struct WheelContactFuncs {
  std::unique_ptr<btCollisionAlgorithmCreateFunc> wheel_first, triangle_first;
  std::vector<std::unique_ptr<btCollisionAlgorithmCreateFunc>> ground;  // whole grounds
};
std::unique_ptr<WheelContactFuncs> useAnalyticWheelContact(btCollisionDispatcher& dispatcher,
                                                           btCollisionConfiguration& config,
                                                           bool walk_ground = true);

}  // namespace hapsim::engine
