#include "engine/wheel_contact.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionShapes/btConcaveShape.h>
#include <BulletCollision/CollisionShapes/btTriangleCallback.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>
#include <LinearMath/btAabbUtil2.h>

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

WheelGeometry wheelGeometry(const btCylinderShape& cyl, const btTransform& wt) {
  WheelGeometry g;
  const btVector3 half = cyl.getHalfExtentsWithMargin();
  g.center = eig(wt.getOrigin());
  g.axis = eig(wt.getBasis().getColumn(1));
  g.radius = half.x();
  g.half_width = half.y();
  return g;
}

// The wheel's contacts with one triangle (vertices in the frame `tt` puts in the world) closer
// than `manifold`'s breaking distance
WheelContacts triangleContacts(const WheelGeometry& g, const btTransform& tt,
                               const btVector3* vertices, const btPersistentManifold* manifold,
                               const btManifoldResult* out) {
  const std::array<Eigen::Vector3d, 3> v = {eig(tt(vertices[0])), eig(tt(vertices[1])),
                                            eig(tt(vertices[2]))};
  return wheelTriangleContacts(
      g, v, manifold->getContactBreakingThreshold() + out->m_closestPointDistanceThreshold);
}

// Adds contacts to `out`'s manifold. `swapped`: the triangle is out's first body.
void addContacts(const WheelContacts& c, btPersistentManifold* manifold, bool swapped,
                 btManifoldResult* out) {
  out->setPersistentManifold(manifold);
  for (int i = 0; i < c.count; ++i) {
    const WheelContactPoint& p = c.points[i];
    // Bullet's convention: the normal on B (the second body) and the point on B
    if (!swapped)
      out->addContactPoint(bt(p.normal), bt(p.on_ground), btScalar(p.distance));
    else
      out->addContactPoint(bt(-p.normal), bt(p.on_ground + p.distance * p.normal),
                           btScalar(p.distance));
  }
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
    const WheelContacts c =
        triangleContacts(wheelGeometry(*cyl, wheel_w->getWorldTransform()),
                         tri_w->getWorldTransform(), tri->m_vertices1, manifold_, out);
    if (c.unsupported)
      general(w0, w1, info, out);
    else
      addContacts(c, manifold_, swapped_, out);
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

// Bullet's collision algorithm for a wheel and a whole concave ground (heightfield or mesh): it
// walks the triangles under the wheel's box itself and meets each with wheelTriangleContacts(),
// where Bullet's convex-concave algorithm would create, dispatch and free one algorithm per
// triangle. It does what that algorithm does otherwise: the same box (the wheel's, padded by the
// ground's margin) and triangle test, the same triangle order, each triangle as the result's
// body while its points are added (so the internal-edge callback sees it), the same manifold
// refresh, and Bullet's own algorithm for what has no closed form here.
class WheelGroundAlgorithm : public btCollisionAlgorithm {
 public:
  WheelGroundAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                       btCollisionAlgorithmCreateFunc* general, bool swapped)
      : btCollisionAlgorithm(ci), general_(general), swapped_(swapped) {}
  ~WheelGroundAlgorithm() override {
    if (fallback_) {
      fallback_->~btCollisionAlgorithm();
      m_dispatcher->freeCollisionAlgorithm(fallback_);
    }
    if (manifold_) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                        const btDispatcherInfo& info, btManifoldResult* out) override {
    const btCollisionObjectWrapper* wheel_w = swapped_ ? w1 : w0;
    const btCollisionObjectWrapper* ground_w = swapped_ ? w0 : w1;
    const auto* cyl = static_cast<const btCylinderShape*>(wheel_w->getCollisionShape());
    // a cylinder about another axis has no closed form here (closest-point queries never come
    // here: the algorithm is registered for contact points only)
    if (cyl->getUpAxis() != 1) return general(w0, w1, info, out);
    const auto* ground = static_cast<const btConcaveShape*>(ground_w->getCollisionShape());
    if (!manifold_)
      manifold_ = m_dispatcher->getNewManifold(wheel_w->getCollisionObject(),
                                               ground_w->getCollisionObject());
    out->setPersistentManifold(manifold_);
    manifold_->setBodies(wheel_w->getCollisionObject(), ground_w->getCollisionObject());

    Walk walk;
    walk.self = this;
    walk.wheel_w = wheel_w;
    walk.ground_w = ground_w;
    walk.info = &info;
    walk.out = out;
    walk.margin = ground->getMargin();
    walk.wheel = wheelGeometry(*cyl, wheel_w->getWorldTransform());
    const btTransform in_ground =
        ground_w->getWorldTransform().inverse() * wheel_w->getWorldTransform();
    cyl->getAabb(in_ground, walk.lo, walk.hi);
    const btVector3 extra(walk.margin, walk.margin, walk.margin);
    walk.lo -= extra;
    walk.hi += extra;
    ground->processAllTriangles(&walk, walk.lo, walk.hi);
    out->refreshContactPoints();
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return btScalar(1);  // the worlds step discretely; the wheels' CCD is the world's sweep
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_) manifolds.push_back(manifold_);
    if (fallback_) fallback_->getAllContactManifolds(manifolds);
  }

 private:
  struct Walk : btTriangleCallback {
    WheelGroundAlgorithm* self = nullptr;
    const btCollisionObjectWrapper* wheel_w = nullptr;
    const btCollisionObjectWrapper* ground_w = nullptr;
    const btDispatcherInfo* info = nullptr;
    btManifoldResult* out = nullptr;
    WheelGeometry wheel;
    btScalar margin = 0;
    btVector3 lo, hi;

    void processTriangle(btVector3* v, int part, int index) override {
      if (!TestTriangleAgainstAabb2(v, lo, hi)) return;
      const WheelContacts c =
          triangleContacts(wheel, ground_w->getWorldTransform(), v, self->manifold_, out);
      if (!c.unsupported && c.count == 0) return;  // most triangles under the box
      btTriangleShape tri(v[0], v[1], v[2]);
      tri.setMargin(margin);
      btCollisionObjectWrapper tri_w(ground_w, &tri, ground_w->getCollisionObject(),
                                     ground_w->getWorldTransform(), part, index);
      // the triangle stands in for the ground as the result's body while its points go in
      const bool ground_first = out->getBody0Internal() == ground_w->getCollisionObject();
      const btCollisionObjectWrapper* kept =
          ground_first ? out->getBody0Wrap() : out->getBody1Wrap();
      if (ground_first) {
        out->setBody0Wrap(&tri_w);
        out->setShapeIdentifiersA(part, index);
      } else {
        out->setBody1Wrap(&tri_w);
        out->setShapeIdentifiersB(part, index);
      }
      if (!c.unsupported) {
        addContacts(c, self->manifold_, false, out);
      } else {
        // Bullet's own algorithm for this triangle, as its convex-concave algorithm would run it
        btCollisionAlgorithm* algo = self->m_dispatcher->findAlgorithm(
            wheel_w, &tri_w, self->manifold_, BT_CONTACT_POINT_ALGORITHMS);
        algo->processCollision(wheel_w, &tri_w, *info, out);
        algo->~btCollisionAlgorithm();
        self->m_dispatcher->freeCollisionAlgorithm(algo);
      }
      if (ground_first)
        out->setBody0Wrap(kept);
      else
        out->setBody1Wrap(kept);
    }
  };

  void general(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
               const btDispatcherInfo& info, btManifoldResult* out) {
    if (!fallback_) {
      btCollisionAlgorithmConstructionInfo ci(m_dispatcher, 0);
      fallback_ = general_->CreateCollisionAlgorithm(ci, w0, w1);
    }
    fallback_->processCollision(w0, w1, info, out);
  }

  btCollisionAlgorithmCreateFunc* general_;
  bool swapped_;
  btPersistentManifold* manifold_ = nullptr;
  btCollisionAlgorithm* fallback_ = nullptr;
};

// Bullet's create function for one of the algorithms above; `general` is Bullet's own for the
// pair, for the cases without a closed form
template <class Algorithm>
struct WheelCreateFunc : btCollisionAlgorithmCreateFunc {
  explicit WheelCreateFunc(btCollisionAlgorithmCreateFunc* g, bool swapped) : general(g) {
    m_swapped = swapped;
  }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper*,
                                                 const btCollisionObjectWrapper*) override {
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(Algorithm));
    return new (mem) Algorithm(ci, general, m_swapped);
  }
  btCollisionAlgorithmCreateFunc* general;
};

class TightWheelCylinder final : public btCylinderShape {
 public:
  using btCylinderShape::btCylinderShape;
  void getAabb(const btTransform& t, btVector3& lo, btVector3& hi) const override {
    const btVector3 half = getHalfExtentsWithMargin();
    const btVector3 axis = t.getBasis().getColumn(1);
    const btScalar pad = getContactBreakingThreshold(gContactBreakingThreshold);
    btVector3 e;
    for (int i = 0; i < 3; ++i) {
      const btScalar a = axis[i];
      e[i] =
          half.y() * btFabs(a) + half.x() * btSqrt(btMax(btScalar(0), btScalar(1) - a * a)) + pad;
    }
    lo = t.getOrigin() - e;
    hi = t.getOrigin() + e;
  }
  // Bullet derives the angular motion disc, and from it the contact-breaking distance, from the
  // bounding sphere of the box at the identity: that stays Bullet's own
  void getBoundingSphere(btVector3& center, btScalar& radius) const override {
    btTransform identity;
    identity.setIdentity();
    btVector3 lo, hi;
    btCylinderShape::getAabb(identity, lo, hi);
    radius = (hi - lo).length() * btScalar(0.5);
    center = (lo + hi) * btScalar(0.5);
  }
};

}  // namespace

std::unique_ptr<btCylinderShape> makeTightWheelCylinder(const btVector3& half_extents) {
  return std::make_unique<TightWheelCylinder>(half_extents);
}

std::unique_ptr<WheelContactFuncs> useAnalyticWheelContact(btCollisionDispatcher& dispatcher,
                                                           btCollisionConfiguration& config,
                                                           bool walk_ground) {
  auto f = std::make_unique<WheelContactFuncs>();
  f->wheel_first = std::make_unique<WheelCreateFunc<WheelTriangleAlgorithm>>(
      config.getCollisionAlgorithmCreateFunc(CYLINDER_SHAPE_PROXYTYPE, TRIANGLE_SHAPE_PROXYTYPE),
      false);
  f->triangle_first = std::make_unique<WheelCreateFunc<WheelTriangleAlgorithm>>(
      config.getCollisionAlgorithmCreateFunc(TRIANGLE_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE),
      true);
  dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, TRIANGLE_SHAPE_PROXYTYPE,
                                         f->wheel_first.get());
  dispatcher.registerCollisionCreateFunc(TRIANGLE_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE,
                                         f->triangle_first.get());
  if (!walk_ground) return f;
  for (const int ground : {TERRAIN_SHAPE_PROXYTYPE, TRIANGLE_MESH_SHAPE_PROXYTYPE}) {
    f->ground.push_back(std::make_unique<WheelCreateFunc<WheelGroundAlgorithm>>(
        config.getCollisionAlgorithmCreateFunc(CYLINDER_SHAPE_PROXYTYPE, ground), false));
    dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, ground,
                                           f->ground.back().get());
    f->ground.push_back(std::make_unique<WheelCreateFunc<WheelGroundAlgorithm>>(
        config.getCollisionAlgorithmCreateFunc(ground, CYLINDER_SHAPE_PROXYTYPE), true));
    dispatcher.registerCollisionCreateFunc(ground, CYLINDER_SHAPE_PROXYTYPE,
                                           f->ground.back().get());
  }
  return f;
}

}  // namespace hapsim::engine
