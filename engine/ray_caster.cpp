#include "engine/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/convex_solid.h"
#include "engine/fp_env.h"

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace hapsim::engine {
namespace {

// one thread: hapsim runs many simulations as parallel processes, and a single-threaded build
// is the same structure on every run. One ISA: SSE2, which every x86-64 CPU has, so the hit and
// miss decisions are the same instructions everywhere (docs/determinism.md). HAPSIM_EMBREE_ISA
// picks another one to show that the answers do not depend on it (tests/determinism).
constexpr const char* kDefaultIsa = "sse2";
// MXCSR flush-to-zero and denormals-are-zero bits, which Embree asks callers to set
constexpr unsigned kFtzDazBits = 0x8040;
// packets of 8: one beam's adjacent azimuths are nearly parallel and walk the same BVH nodes
// (about 15% faster than single rays here; 4 and 16 were slower than 8, before the coherent flag)
static_assert(RayCaster::kPacket == 8, "the cast loops use rtcIntersect8");
// the geometry id of the one geometry in each Embree scene
constexpr unsigned kSceneGeometry = 0;
// an obstacle's bounding box is grown by this much against float rounding (m)
constexpr double kBoxMargin = 0.01;
// Embree is asked for hits up to this factor beyond the caller's bound: whether a hit is within
// it is then decided on the recomputed range, not on Embree's (relative, about 100 float ulps)
constexpr float kTfarSlack = 1.00001f;
// a recomputed hit this close to a triangle's edge (barycentric, about 0.1 mm on a 10 cm cell)
// may belong to a neighbour: there every triangle around is tried
constexpr double kEdgeMargin = 1e-3;

// sets FTZ/DAZ for the lifetime of the object and restores the caller's MXCSR after
class FlushDenormals {
 public:
#if defined(__SSE__)
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFtzDazBits); }
  ~FlushDenormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

// A surface as Embree holds it (its buffers live as long as the scene), so that ranges can be
// recomputed here. Embree's t is T * rcp(den), and the approximate reciprocal (rcpps) differs
// between CPU makers and ISAs in the last bits; Embree is used to find the triangle, and the range
// is computed again in double from the float vertices, the same on every CPU.
struct Surface {
  const float* v = nullptr;       // xyz per vertex
  const unsigned* tri = nullptr;  // 3 per triangle; null for a grid
  unsigned nx = 0, ny = 0;        // a grid's samples; its primitive k is cell k, two triangles
  // a mesh's triangles around each vertex (vertices welded by position): around[start[w]...]
  std::vector<unsigned> weld, start, around;

  Eigen::Vector3d vertex(unsigned i) const {
    return {double(v[3 * i]), double(v[3 * i + 1]), double(v[3 * i + 2])};
  }
  // triangle k's corners: a grid's even k is cell k / 2's (ix,iy)-(ix+1,iy)-(ix+1,iy+1), odd k
  // its (ix,iy)-(ix+1,iy+1)-(ix,iy+1) (HeightGrid's triangulation)
  std::array<unsigned, 3> corners(unsigned k) const {
    if (tri) return {tri[3 * k], tri[3 * k + 1], tri[3 * k + 2]};
    const unsigned cell = k / 2, ix = cell % (nx - 1), iy = cell / (nx - 1);
    const unsigned a = iy * nx + ix;
    return k % 2 == 0 ? std::array<unsigned, 3>{a, a + 1, a + nx + 1}
                      : std::array<unsigned, 3>{a, a + nx + 1, a + nx};
  }
  // the triangles of Embree's primitive `prim`
  void ofPrimitive(unsigned prim, std::vector<unsigned>& out) const {
    out.clear();
    if (tri) {
      out.push_back(prim);
    } else {
      out.push_back(2 * prim);
      out.push_back(2 * prim + 1);
    }
  }
  // every triangle that shares a corner with one of primitive `prim`'s
  void neighbours(unsigned prim, std::vector<unsigned>& out) const {
    out.clear();
    if (!tri) {
      const int cx = int(prim % (nx - 1)), cy = int(prim / (nx - 1));
      for (int iy = std::max(cy - 1, 0); iy <= std::min(cy + 1, int(ny) - 2); ++iy)
        for (int ix = std::max(cx - 1, 0); ix <= std::min(cx + 1, int(nx) - 2); ++ix) {
          const unsigned cell = unsigned(iy) * (nx - 1) + unsigned(ix);
          out.push_back(2 * cell);
          out.push_back(2 * cell + 1);
        }
      return;
    }
    for (int c = 0; c < 3; ++c) {
      const unsigned w = weld[tri[3 * prim + c]];
      out.insert(out.end(), around.begin() + start[w], around.begin() + start[w + 1]);
    }
  }
  // a mesh's adjacency; vertices at the same position are one (meshes may repeat them)
  void buildAdjacency(size_t vertices, size_t triangles) {
    std::vector<unsigned> order(vertices);
    std::iota(order.begin(), order.end(), 0u);
    const auto key = [&](unsigned i) {
      return std::array<float, 3>{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    };
    std::sort(order.begin(), order.end(),
              [&](unsigned a, unsigned b) { return key(a) != key(b) ? key(a) < key(b) : a < b; });
    weld.assign(vertices, 0);
    unsigned welded = 0;
    for (size_t i = 0; i < order.size(); ++i) {
      if (i > 0 && key(order[i]) != key(order[i - 1])) ++welded;
      weld[order[i]] = welded;
    }
    start.assign(size_t(welded) + 2, 0);
    for (size_t k = 0; k < 3 * triangles; ++k) ++start[weld[tri[k]] + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    around.resize(3 * triangles);
    std::vector<unsigned> fill(start.begin(), start.end() - 1);
    for (size_t k = 0; k < 3 * triangles; ++k) around[fill[weld[tri[k]]]++] = unsigned(k / 3);
  }

  // the range along o + t d to triangle k and how far inside it the hit is (the least
  // barycentric coordinate: >= 0 inside)
  std::pair<double, double> hit(unsigned k, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& d) const {
    const auto c = corners(k);
    const Eigen::Vector3d a = vertex(c[0]), b = vertex(c[1]), e = vertex(c[2]);
    const Eigen::Vector3d n = (b - a).cross(e - a);
    const double den = n.dot(d), nn = n.squaredNorm();
    if (den == 0 || nn == 0) return {std::numeric_limits<double>::infinity(), -1};
    const double t = n.dot(a - o) / den;
    const Eigen::Vector3d p = o + t * d;
    const double la = n.dot((b - p).cross(e - p)), lb = n.dot((e - p).cross(a - p)),
                 lc = n.dot((a - p).cross(b - p));
    return {t, std::min({la, lb, lc}) / nn};
  }
  // the range to the surface along o + t d given Embree's primitive (inf when none): the
  // primitive's triangle when the hit is well inside it, else the nearest triangle around it
  // that the ray meets, which is the same whichever of its neighbours Embree reported
  double range(unsigned prim, const Eigen::Vector3f& of, const Eigen::Vector3f& df,
               std::vector<unsigned>& scratch) const {
    const Eigen::Vector3d o = of.cast<double>(), d = df.cast<double>();
    ofPrimitive(prim, scratch);
    for (unsigned k : scratch)
      if (const auto [t, inside] = hit(k, o, d); inside > kEdgeMargin && t >= 0) return t;
    neighbours(prim, scratch);
    double best = std::numeric_limits<double>::infinity();
    for (unsigned k : scratch)
      if (const auto [t, inside] = hit(k, o, d); inside >= 0 && t >= 0) best = std::min(best, t);
    return best;
  }
};

Surface addMesh(RTCDevice device, RTCScene scene, const TriangleMesh& mesh,
                const Eigen::Isometry3d& pose, unsigned id) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f p = (pose * mesh.vertices[i].cast<double>()).cast<float>();
    v[3 * i] = p.x(), v[3 * i + 1] = p.y(), v[3 * i + 2] = p.z();
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, id);
  rtcReleaseGeometry(geom);
  Surface surface;
  surface.v = v;
  surface.tri = idx;
  surface.buildAdjacency(mesh.vertices.size(), mesh.triangles.size());
  return surface;
}

// a grid ground as Embree quads: half the primitives of its triangles and ~6% faster rays. Quad
// (v0, v1, v2, v3) is split along v1-v3, so v1 = (ix, iy) and v3 = (ix + 1, iy + 1) give
// HeightGrid's diagonal.
Surface addGrid(RTCDevice device, RTCScene scene, const HeightGrid& g, unsigned id) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        static_cast<size_t>(g.nx) * g.ny));
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const size_t i = static_cast<size_t>(iy) * g.nx + ix;
      v[3 * i] = static_cast<float>(g.origin.x() + ix * g.dx);
      v[3 * i + 1] = static_cast<float>(g.origin.y() + iy * g.dy);
      v[3 * i + 2] = g.at(ix, iy);
    }
  auto* q = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                              4 * sizeof(unsigned), static_cast<size_t>(g.nx - 1) * (g.ny - 1)));
  const auto nx = static_cast<unsigned>(g.nx);
  size_t k = 0;
  for (int iy = 0; iy + 1 < g.ny; ++iy)
    for (int ix = 0; ix + 1 < g.nx; ++ix) {
      const unsigned a = static_cast<unsigned>(iy) * nx + static_cast<unsigned>(ix);
      q[k++] = a + nx;
      q[k++] = a;
      q[k++] = a + 1;
      q[k++] = a + nx + 1;
    }
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, id);
  rtcReleaseGeometry(geom);
  Surface surface;
  surface.v = v;
  surface.nx = nx;
  surface.ny = static_cast<unsigned>(g.ny);
  return surface;
}

// one packet of up to 8 rays from `origin`; lane k is ray rays[k] (or k itself when rays is null)
struct Packet {
  alignas(32) int valid[RayCaster::kPacket];
  RTCRayHit8 rh;

  Packet(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, const int* rays, int first,
         int m, float max_range, const RayHit* prior) {
    for (int k = 0; k < RayCaster::kPacket; ++k) {
      const int r = index(rays, first, std::min(k, m - 1));
      valid[k] = k < m ? -1 : 0;
      rh.ray.org_x[k] = origin.x(), rh.ray.org_y[k] = origin.y(), rh.ray.org_z[k] = origin.z();
      rh.ray.dir_x[k] = dirs[r].x(), rh.ray.dir_y[k] = dirs[r].y(), rh.ray.dir_z[k] = dirs[r].z();
      rh.ray.tnear[k] = 0.0f;
      rh.ray.tfar[k] = (prior ? std::min(prior[r].range, max_range) : max_range) * kTfarSlack;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = ~0u;
      rh.ray.id[k] = 0;
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
  }
  static int index(const int* rays, int first, int k) { return rays ? rays[first + k] : first + k; }
  void intersect(RTCScene scene) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    // a packet's rays leave one point nearly parallel: Embree's coherent traversal walks the BVH
    // once for all lanes (hills scan 2.6 -> 1.5 ms; agreement with Bullet unchanged, though ranges
    // differ from the incoherent walk in the last bits, so closed-loop trajectories change)
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect8(valid, scene, &context, &rh);
  }
  // writes the lanes that hit as `target` (each scene holds one geometry), with the range
  // recomputed on `surface`, into hits[] when nearer than what was there and not beyond max_range
  void store(const Surface& surface, const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs,
             const int* rays, int first, int m, float max_range, RayHit* hits,
             int16_t target) const {
    thread_local std::vector<unsigned> scratch;  // the triangles tried, kept between packets
    for (int k = 0; k < m; ++k) {
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      const int r = index(rays, first, k);
      const auto t = static_cast<float>(surface.range(rh.hit.primID[k], origin, dirs[r], scratch));
      if (t <= max_range && t < hits[r].range) hits[r] = {t, target};
    }
  }
};

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene ground = nullptr;
  Surface ground_surface;
  // per obstacle: its face planes when it is convex (ConvexSolid), else an Embree scene of its own
  std::vector<std::optional<ConvexSolid>> convex;
  std::vector<RTCScene> each_obstacle;    // null for the convex ones
  std::vector<Surface> obstacle_surface;  // empty for the convex ones
  ~Impl() {
    for (RTCScene s : each_obstacle)
      if (s) rtcReleaseScene(s);
    if (ground) rtcReleaseScene(ground);
    if (device) rtcReleaseDevice(device);
  }
  RTCScene newScene() const {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    return scene;
  }
};

RayCaster::RayCaster(const Terrain& terrain, int threads) : impl_(std::make_unique<Impl>()) {
  setThreads(threads);
  if (terrain.obstacles.size() > static_cast<size_t>(kMaxObstacles))
    throw std::invalid_argument("RayCaster: " + std::to_string(terrain.obstacles.size()) +
                                " obstacles; at most kMaxObstacles");
  const std::string config = "threads=1,isa=" + embreeIsa();
  impl_->device = rtcNewDevice(config.c_str());
  if (!impl_->device)
    throw std::runtime_error("embree: rtcNewDevice(\"" + config +
                             "\") failed (is the ISA supported?)");
  // one geometry per scene, always id 0: Embree sizes a scene's geometry table by the largest
  // id in it, so ids counting up across the obstacles' own scenes cost memory quadratic in their
  // number (20,000 obstacles: 6 GB). The cast functions know which target a scene is.
  impl_->ground = impl_->newScene();
  if (terrain.grid)
    impl_->ground_surface = addGrid(impl_->device, impl_->ground, *terrain.grid, kSceneGeometry);
  else
    impl_->ground_surface = addMesh(impl_->device, impl_->ground, terrain.ground,
                                    Eigen::Isometry3d::Identity(), kSceneGeometry);
  rtcCommitScene(impl_->ground);
  triangles_ = static_cast<int64_t>(terrain.ground.triangles.size());
  for (size_t i = 0; i < terrain.obstacles.size(); ++i) {
    const Obstacle& ob = terrain.obstacles[i];
    // world-frame vertices rounded to float, the positions Embree would be given
    std::vector<Eigen::Vector3d> world;
    for (const auto& v : ob.mesh.vertices)
      world.push_back((ob.pose * v.cast<double>()).cast<float>().cast<double>());
    impl_->convex.push_back(ConvexSolid::fromMesh(world, ob.mesh.triangles));
    RTCScene own = nullptr;
    Surface surface;
    if (!impl_->convex.back()) {
      own = impl_->newScene();
      surface = addMesh(impl_->device, own, ob.mesh, ob.pose, kSceneGeometry);
      rtcCommitScene(own);
    }
    impl_->each_obstacle.push_back(own);
    impl_->obstacle_surface.push_back(std::move(surface));
    triangles_ += static_cast<int64_t>(ob.mesh.triangles.size());
    Eigen::AlignedBox3d box;
    for (const auto& v : world) box.extend(v);
    box.min().array() -= kBoxMargin;
    box.max().array() += kBoxMargin;
    boxes_.push_back(box);
  }
  if (const RTCError e = rtcGetDeviceError(impl_->device); e != RTC_ERROR_NONE)
    throw std::runtime_error("embree: scene build failed, error " + std::to_string(e));
}

RayCaster::~RayCaster() = default;

std::string embreeIsa() {
  const char* isa = std::getenv("HAPSIM_EMBREE_ISA");
  return isa && *isa ? isa : kDefaultIsa;
}

std::string embreeVersion() { return RTC_VERSION_STRING; }

void RayCaster::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("RayCaster: threads must be >= 1");
  threads_ = threads;
}

RayHit RayCaster::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                       float max_range) const {
  RayHit hit;
  castFan(origin, &dir, 1, max_range, &hit);
  return hit;
}

void RayCaster::castFan(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int n,
                        float max_range, RayHit* hits) const {
  std::fill(hits, hits + n, RayHit::miss());
  // every ray against every obstacle, in obstacle order (a nearer hit replaces the one before),
  // then the ground
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  for (size_t i = 0; i < boxes_.size(); ++i)
    castObstacle(static_cast<int>(i), origin, dirs, all.data(), n, max_range, hits);
  castGround(origin, dirs, n, max_range, hits);
}

void RayCaster::castGround(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int n,
                           float max_range, RayHit* hits) const {
  // thread t takes packets t, t + threads, t + 2 threads, ...: neighbouring packets cost about
  // the same (a contiguous split would give one thread the beams that look down, which meet the
  // ground soon, and the other the ones that look up). Every packet, and so every answer, is the
  // same whatever the thread count.
  const int packets = (n + kPacket - 1) / kPacket;
  const auto cast = [&](int first) {
    if (first > 0) pinFloatingPoint();
    const FlushDenormals ftz;
    for (int k = first; k < packets; k += threads_) {
      const int i0 = k * kPacket;
      const int m = std::min(kPacket, n - i0);
      Packet p(origin, dirs, nullptr, i0, m, max_range, hits);
      p.intersect(impl_->ground);
      p.store(impl_->ground_surface, origin, dirs, nullptr, i0, m, max_range, hits, kGroundTarget);
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < std::min(threads_, packets); ++t) workers.emplace_back(cast, t);
  cast(0);
  for (std::thread& w : workers) w.join();
}

void RayCaster::castObstacle(int index, const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs,
                             const int* rays, int count, float max_range, RayHit* hits) const {
  const auto& convex = impl_->convex.at(static_cast<size_t>(index));
  if (convex) {
    std::array<float, ConvexSolid::kMaxPlanes> offsets;
    convex->offsets(origin.cast<double>(), offsets.data());
    const auto target = static_cast<int16_t>(index + kFirstObstacleTarget);
    for (int i = 0; i < count; ++i) {
      const int r = rays[i];
      const float t = convex->firstHit(offsets.data(), dirs[r], std::min(hits[r].range, max_range));
      if (t < hits[r].range) hits[r] = {t, target};
    }
    return;
  }
  const FlushDenormals ftz;
  RTCScene scene = impl_->each_obstacle.at(static_cast<size_t>(index));
  for (int i0 = 0; i0 < count; i0 += kPacket) {
    const int m = std::min(kPacket, count - i0);
    Packet p(origin, dirs, rays, i0, m, max_range, hits);
    p.intersect(scene);
    p.store(impl_->obstacle_surface[static_cast<size_t>(index)], origin, dirs, rays, i0, m,
            max_range, hits, static_cast<int16_t>(index + kFirstObstacleTarget));
  }
}

}  // namespace hapsim::engine
