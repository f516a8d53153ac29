#include "engine/terrain_shape.h"

#include <BulletCollision/BroadphaseCollision/btQuantizedBvh.h>
#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletCollision/CollisionShapes/btTriangleInfoMap.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapsim::engine {
namespace {

// height data axis for btHeightfieldTerrainShape: z
constexpr int kUpAxisZ = 2;
// Bullet's quantized BVH packs a triangle's part and index into one 31-bit field, 10 bits for the
// part: a part holds at most 2^21 triangles (an index past that corrupts the part number and
// crashes the first query that meets it), and a mesh at most 2^10 parts
constexpr size_t kMaxPartTriangles = size_t{1} << (31 - MAX_NUM_PARTS_IN_BITS);
constexpr size_t kMaxParts = size_t{1} << MAX_NUM_PARTS_IN_BITS;

bool onContactAdded(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int /*part0*/,
                    int /*index0*/, const btCollisionObjectWrapper* w1, int part1, int index1) {
  // Bullet hands the concave side as object 1 (the convex-concave algorithm orders it so);
  // btAdjustInternalEdgeContacts reads the contact's B side, so only that case is adjusted
  if (w1->getCollisionShape()->getShapeType() == TRIANGLE_SHAPE_PROXYTYPE)
    btAdjustInternalEdgeContacts(cp, w1, w0, part1, index1);
  return false;  // the return value is ignored by Bullet
}

btTransform toBt(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d& p = pose.translation();
  return btTransform(
      btMatrix3x3(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
      btVector3(p.x(), p.y(), p.z()));
}

}  // namespace

struct TerrainCollision::Part {
  std::vector<btScalar> vertices;  // x, y, z per vertex (m)
  std::vector<int> indices;        // 3 per triangle
  std::vector<float> heights;      // heightfield samples
  std::unique_ptr<btTriangleIndexVertexArray> mesh;
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btTriangleInfoMap> edges;
  std::unique_ptr<btRigidBody> body;
};

void installInternalEdgeCallback() { gContactAddedCallback = onContactAdded; }

TerrainCollision::TerrainCollision(const Terrain& terrain, const TerrainCollisionOptions& opt)
    : friction_(terrain.friction) {
  installInternalEdgeCallback();
  if (terrain.grid && !opt.force_mesh) {
    heightfield_ = true;
    const HeightGrid& g = *terrain.grid;
    float zmin = g.z.front(), zmax = g.z.front();
    for (float z : g.z) {
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
    // the shape is centred on its grid and on the middle of its height range
    const btVector3 centre(g.origin.x() + 0.5 * (g.nx - 1) * g.dx,
                           g.origin.y() + 0.5 * (g.ny - 1) * g.dy, 0.5 * (zmin + zmax));
    makeBody(addHeightfield(g, opt.internal_edges), btTransform(btMatrix3x3::getIdentity(), centre),
             opt.internal_edges);
  } else {
    makeBody(addMeshPart(terrain.ground, opt.internal_edges), btTransform::getIdentity(),
             opt.internal_edges);
  }
  for (const auto& ob : terrain.obstacles)
    makeBody(addMeshPart(ob.mesh, opt.internal_edges), toBt(ob.pose), opt.internal_edges);
}

TerrainCollision::~TerrainCollision() = default;

TerrainCollision::Part& TerrainCollision::addMeshPart(const TriangleMesh& m, bool internal_edges) {
  auto part = std::make_unique<Part>();
  part->vertices.reserve(3 * m.vertices.size());
  for (const auto& v : m.vertices)
    part->vertices.insert(part->vertices.end(), {v.x(), v.y(), v.z()});
  part->indices.reserve(3 * m.triangles.size());
  for (const auto& t : m.triangles)
    for (uint32_t i : t) part->indices.push_back(static_cast<int>(i));
  // triangles in parts of at most kMaxPartTriangles, each indexing the one shared vertex array
  const size_t parts = (m.triangles.size() + kMaxPartTriangles - 1) / kMaxPartTriangles;
  if (parts > kMaxParts)
    throw std::length_error("TerrainCollision: " + std::to_string(m.triangles.size()) +
                            " triangles is more than Bullet's 2^31 per mesh");
  part->mesh = std::make_unique<btTriangleIndexVertexArray>();
  // (one part even for no triangles, as Bullet's single-mesh constructor makes)
  for (size_t first = 0; first == 0 || first < m.triangles.size(); first += kMaxPartTriangles) {
    btIndexedMesh im;
    im.m_numTriangles = static_cast<int>(std::min(kMaxPartTriangles, m.triangles.size() - first));
    im.m_triangleIndexBase =
        reinterpret_cast<const unsigned char*>(part->indices.data() + 3 * first);
    im.m_triangleIndexStride = 3 * sizeof(int);
    im.m_numVertices = static_cast<int>(m.vertices.size());
    im.m_vertexBase = reinterpret_cast<const unsigned char*>(part->vertices.data());
    im.m_vertexStride = 3 * sizeof(btScalar);
    part->mesh->addIndexedMesh(im, PHY_INTEGER);
  }
  auto shape = std::make_unique<btBvhTriangleMeshShape>(part->mesh.get(), true);
  shape->setMargin(0);
  if (internal_edges) {
    part->edges = std::make_unique<btTriangleInfoMap>();
    btGenerateInternalEdgeInfo(shape.get(), part->edges.get());
  }
  part->shape = std::move(shape);
  parts_.push_back(std::move(part));
  return *parts_.back();
}

TerrainCollision::Part& TerrainCollision::addHeightfield(const HeightGrid& g, bool internal_edges) {
  auto part = std::make_unique<Part>();
  part->heights = g.z;
  const auto [lo, hi] = std::minmax_element(part->heights.begin(), part->heights.end());
  // flipQuadEdges = true splits each quad along (ix,iy)-(ix+1,iy+1), as HeightGrid does
  auto shape = std::make_unique<btHeightfieldTerrainShape>(g.nx, g.ny, part->heights.data(), *lo,
                                                           *hi, kUpAxisZ, true);
  shape->setLocalScaling(btVector3(g.dx, g.dy, 1));
  shape->setFlipTriangleWinding(true);  // faces up (+Z); the edge fix needs it
  shape->setMargin(0);
  shape->buildAccelerator();
  if (internal_edges) {
    part->edges = std::make_unique<btTriangleInfoMap>();
    btGenerateInternalEdgeInfo(shape.get(), part->edges.get());
  }
  part->shape = std::move(shape);
  parts_.push_back(std::move(part));
  return *parts_.back();
}

void TerrainCollision::makeBody(Part& part, const btTransform& pose, bool edge_callback) {
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, part.shape.get());
  info.m_startWorldTransform = pose;
  info.m_friction = static_cast<btScalar>(friction_);
  info.m_rollingFriction = 0;  // combined rolling friction adds the ground's term (docs/engine.md)
  info.m_spinningFriction = 0;
  part.body = std::make_unique<btRigidBody>(info);
  if (edge_callback)
    part.body->setCollisionFlags(part.body->getCollisionFlags() |
                                 btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
}

btRigidBody& TerrainCollision::ground() { return *parts_.front()->body; }

std::vector<btRigidBody*> TerrainCollision::bodies() const {
  std::vector<btRigidBody*> out;
  for (const auto& p : parts_) out.push_back(p->body.get());
  return out;
}

void TerrainCollision::addTo(btDynamicsWorld& world) {
  for (const auto& p : parts_) world.addRigidBody(p->body.get());
}

void TerrainCollision::removeFrom(btDynamicsWorld& world) {
  for (const auto& p : parts_) world.removeRigidBody(p->body.get());
}

double groundHeight(const Terrain& terrain, double x, double y) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (terrain.grid) {
    const HeightGrid& g = *terrain.grid;
    const double fx = (x - g.origin.x()) / g.dx, fy = (y - g.origin.y()) / g.dy;
    if (!(fx >= 0 && fy >= 0 && fx <= g.nx - 1 && fy <= g.ny - 1)) return kNaN;
    const int ix = std::min(static_cast<int>(fx), g.nx - 2);
    const int iy = std::min(static_cast<int>(fy), g.ny - 2);
    const double u = fx - ix, v = fy - iy;
    const double z00 = g.at(ix, iy), z10 = g.at(ix + 1, iy);
    const double z01 = g.at(ix, iy + 1), z11 = g.at(ix + 1, iy + 1);
    // the two triangles of the quad meet on the (0,0)-(1,1) diagonal
    return u >= v ? z00 + (z10 - z00) * u + (z11 - z10) * v
                  : z00 + (z11 - z01) * u + (z01 - z00) * v;
  }
  // vertical line against every ground triangle (2D barycentric test), highest hit wins
  double best = kNaN;
  const auto& m = terrain.ground;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = m.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = m.vertices[t[2]].cast<double>();
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (det == 0) continue;  // vertical triangle: no single height
    const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
    const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
    if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
    const double z = a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z());
    if (std::isnan(best) || z > best) best = z;
  }
  return best;
}

}  // namespace hapsim::engine
