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

/// Makes `dispatcher` meet a Y-axis btCylinderShape and a triangle (a heightfield's or a mesh's)
/// with wheelTriangleContacts() instead of GJK. `config` provides the general algorithm for the
/// unsupported cases. The returned create functions must outlive the dispatcher's use of them.
struct WheelContactFuncs {
  std::unique_ptr<btCollisionAlgorithmCreateFunc> wheel_first, triangle_first;
};
std::unique_ptr<WheelContactFuncs> useAnalyticWheelContact(btCollisionDispatcher& dispatcher,
                                                           btCollisionConfiguration& config);

}  // namespace hapsim::engine
