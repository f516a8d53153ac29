#include "engine/wheel_contact.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>

#include <algorithm>
#include <cmath>
#include <new>

namespace hapsim::engine {

namespace {

// below this the triangle is degenerate (twice its area, m^2)
constexpr double kMinDoubleArea = 1e-12;
// below this sin^2 of the angle between the axle and the triangle's plane, the wheel lies on its
// flat side against the triangle: no tread line, leave it to the general algorithm
constexpr double kMinSin2 = 1e-6;
// clipped tread intervals shorter than this give one contact, not two (m)
constexpr double kSamePoint = 1e-9;
// an edge closer than this to the axle line is deep inside the wheel (m)
constexpr double kMinRadial = 1e-9;
// a clip point inside the tread counts as a crease when it is this much deeper than the other end
// of its interval (m); on a plane the tread line's extreme points are its ends
constexpr double kCreaseTol = 1e-5;

void add(WheelContacts& out, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d) {
  if (out.count < 2) out.points[out.count++] = {p, n, d};
}

// the deepest point of an edge [p, q] inside the wheel's slab (|axial| <= half width), as a
// contact when within `threshold`; `best` keeps the deepest over the edges
void edgeContact(const WheelGeometry& w, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                 double threshold, WheelContactPoint& best, bool& found, bool& unsupported) {
  const Eigen::Vector3d dir = q - p, rel = p - w.center;
  const double u0 = w.axis.dot(rel), du = w.axis.dot(dir);
  double s0 = 0, s1 = 1;
  if (std::abs(du) < 1e-15) {
    if (std::abs(u0) > w.half_width) return;
  } else {
    double a = (-w.half_width - u0) / du, b = (w.half_width - u0) / du;
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a), s1 = std::min(s1, b);
    if (s0 > s1) return;
  }
  // the radial offset from the axle line is linear in s: minimise its length over [s0, s1]
  const Eigen::Vector3d r0 = rel - u0 * w.axis, dr = dir - du * w.axis;
  const double dd = dr.squaredNorm();
  const double s = dd > 0 ? std::clamp(-r0.dot(dr) / dd, s0, s1) : s0;
  const Eigen::Vector3d radial = r0 + s * dr;
  const double rho = radial.norm();
  if (rho < kMinRadial) {
    unsupported = true;
    return;
  }
  const double d = rho - w.radius;
  if (d > threshold || (found && d >= best.distance)) return;
  best = {p + s * dir, -radial / rho, d};
  found = true;
}

}  // namespace

WheelContacts wheelTriangleContacts(const WheelGeometry& w,
                                    const std::array<Eigen::Vector3d, 3>& tri, double threshold) {
  WheelContacts out;
  const Eigen::Vector3d cross = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
  const double len = cross.norm();
  if (len < kMinDoubleArea) return out;
  // the triangle's normal, on the wheel centre's side
  Eigen::Vector3d n = cross / len;
  double hc = n.dot(w.center - tri[0]);
  if (hc < 0) n = -n, hc = -hc;
  const double na = n.dot(w.axis), sin2 = 1 - na * na;
  if (sin2 < kMinSin2) {
    out.unsupported = true;
    return out;
  }
  const double sin_a = std::sqrt(sin2);
  // the tread line: the wheel's lowest points towards the plane, c + t axis + r rad
  const Eigen::Vector3d rad = (na * w.axis - n) / sin_a;
  const Eigen::Vector3d base = w.center + w.radius * rad;
  auto distance = [&](double t) { return hc + t * na - w.radius * sin_a; };
  if (distance(-std::copysign(w.half_width, na)) > threshold) return out;  // all above the plane

  // clip t in [-h, h] to the prism over the triangle
  double t0 = -w.half_width, t1 = w.half_width;
  for (int i = 0; i < 3 && t0 <= t1; ++i) {
    const Eigen::Vector3d& p = tri[i];
    const Eigen::Vector3d& q = tri[(i + 1) % 3];
    const Eigen::Vector3d& o = tri[(i + 2) % 3];
    Eigen::Vector3d m = n.cross(q - p);  // in-plane, towards the inside
    if (m.dot(o - p) < 0) m = -m;
    const double alpha = m.dot(base - p), beta = m.dot(w.axis);
    if (std::abs(beta) < 1e-15) {
      if (alpha < 0) t1 = t0 - 1;  // parallel and outside
    } else if (beta > 0) {
      t0 = std::max(t0, -alpha / beta);
    } else {
      t1 = std::min(t1, -alpha / beta);
    }
  }
  if (t0 <= t1) {
    // face contacts at the ends of the tread line's part over the triangle: a tread end always,
    // a point where the line leaves the triangle only when deeper than the other end (a crease).
    // On a level plane a wheel then has two contacts, its tread ends, whatever triangles lie
    // under it, and Bullet's four-point manifold keeps them from step to step
    const double d0 = distance(t0), d1 = distance(t1);
    const bool single = t1 - t0 < kSamePoint;
    if (d0 <= threshold && (t0 == -w.half_width || d0 < d1 - kCreaseTol || single))
      add(out, base + t0 * w.axis - d0 * n, n, d0);
    if (!single && d1 <= threshold && (t1 == w.half_width || d1 < d0 - kCreaseTol))
      add(out, base + t1 * w.axis - d1 * n, n, d1);
    return out;
  }
  // the tread line is not over the triangle: its edges may still dent the tread (a crest). Only
  // penetrating edges count: the faces beside the tread line on a plane would otherwise add
  // near-miss points that churn the manifold
  WheelContactPoint best;
  bool found = false;
  const double edge_threshold = std::min(threshold, 0.0);
  for (int i = 0; i < 3; ++i)
    edgeContact(w, tri[i], tri[(i + 1) % 3], edge_threshold, best, found, out.unsupported);
  if (out.unsupported) return out;
  if (found) add(out, best.on_ground, best.normal, best.distance);
  return out;
}

namespace {

Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}

// Bullet's collision algorithm for one wheel-triangle pair, created per triangle by the
// convex-concave algorithm, which passes its manifold
class WheelTriangleAlgorithm : public btCollisionAlgorithm {
 public:
  WheelTriangleAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                         btCollisionAlgorithmCreateFunc* general, bool swapped)
      : btCollisionAlgorithm(ci), manifold_(ci.m_manifold), general_(general), swapped_(swapped) {}
  ~WheelTriangleAlgorithm() override {
    if (fallback_) {
      fallback_->~btCollisionAlgorithm();
      m_dispatcher->freeCollisionAlgorithm(fallback_);
    }
  }

  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                        const btDispatcherInfo& info, btManifoldResult* out) override {
    const btCollisionObjectWrapper* wheel_w = swapped_ ? w1 : w0;
    const btCollisionObjectWrapper* tri_w = swapped_ ? w0 : w1;
    const auto* cyl = static_cast<const btCylinderShape*>(wheel_w->getCollisionShape());
    if (!manifold_ || cyl->getUpAxis() != 1) return general(w0, w1, info, out);
    const auto* tri = static_cast<const btTriangleShape*>(tri_w->getCollisionShape());
    const btTransform& wt = wheel_w->getWorldTransform();
    const btTransform& tt = tri_w->getWorldTransform();
    WheelGeometry g;
    const btVector3 half = cyl->getHalfExtentsWithMargin();
    g.center = eig(wt.getOrigin());
    g.axis = eig(wt.getBasis().getColumn(1));
    g.radius = half.x();
    g.half_width = half.y();
    const std::array<Eigen::Vector3d, 3> v = {
        eig(tt(tri->m_vertices1[0])), eig(tt(tri->m_vertices1[1])), eig(tt(tri->m_vertices1[2]))};
    const double threshold =
        manifold_->getContactBreakingThreshold() + out->m_closestPointDistanceThreshold;
    const WheelContacts c = wheelTriangleContacts(g, v, threshold);
    if (c.unsupported) return general(w0, w1, info, out);
    out->setPersistentManifold(manifold_);
    for (int i = 0; i < c.count; ++i) {
      const WheelContactPoint& p = c.points[i];
      // Bullet's convention: the normal on B (the second body) and the point on B
      if (!swapped_)
        out->addContactPoint(bt(p.normal), bt(p.on_ground), btScalar(p.distance));
      else
        out->addContactPoint(bt(-p.normal), bt(p.on_ground + p.distance * p.normal),
                             btScalar(p.distance));
    }
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return btScalar(1);
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (fallback_) fallback_->getAllContactManifolds(manifolds);
  }

 private:
  void general(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
               const btDispatcherInfo& info, btManifoldResult* out) {
    if (!fallback_) {
      btCollisionAlgorithmConstructionInfo ci(m_dispatcher, 0);
      ci.m_manifold = manifold_;
      fallback_ = general_->CreateCollisionAlgorithm(ci, w0, w1);
    }
    fallback_->processCollision(w0, w1, info, out);
  }

  btPersistentManifold* manifold_;
  btCollisionAlgorithmCreateFunc* general_;
  bool swapped_;
  btCollisionAlgorithm* fallback_ = nullptr;
};

struct WheelTriangleCreateFunc : btCollisionAlgorithmCreateFunc {
  explicit WheelTriangleCreateFunc(btCollisionAlgorithmCreateFunc* g, bool swapped) : general(g) {
    m_swapped = swapped;
  }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper*,
                                                 const btCollisionObjectWrapper*) override {
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(WheelTriangleAlgorithm));
    return new (mem) WheelTriangleAlgorithm(ci, general, m_swapped);
  }
  btCollisionAlgorithmCreateFunc* general;
};

}  // namespace

std::unique_ptr<WheelContactFuncs> useAnalyticWheelContact(btCollisionDispatcher& dispatcher,
                                                           btCollisionConfiguration& config) {
  auto f = std::make_unique<WheelContactFuncs>();
  f->wheel_first = std::make_unique<WheelTriangleCreateFunc>(
      config.getCollisionAlgorithmCreateFunc(CYLINDER_SHAPE_PROXYTYPE, TRIANGLE_SHAPE_PROXYTYPE),
      false);
  f->triangle_first = std::make_unique<WheelTriangleCreateFunc>(
      config.getCollisionAlgorithmCreateFunc(TRIANGLE_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE),
      true);
  dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, TRIANGLE_SHAPE_PROXYTYPE,
                                         f->wheel_first.get());
  dispatcher.registerCollisionCreateFunc(TRIANGLE_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE,
                                         f->triangle_first.get());
  return f;
}

}  // namespace hapsim::engine
