#include "engine/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/convex_solid.h"

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace hapsim::engine {
namespace {

// one thread: hapsim runs many simulations as parallel processes, and a single-threaded build
// is the same structure on every run
constexpr const char* kDeviceConfig = "threads=1";
// MXCSR flush-to-zero and denormals-are-zero bits, which Embree asks callers to set
constexpr unsigned kFtzDazBits = 0x8040;
// packets of 8: one beam's adjacent azimuths are nearly parallel and walk the same BVH nodes
// (about 15% faster than single rays here; 4 and 16 were slower than 8, before the coherent flag)
static_assert(RayCaster::kPacket == 8, "the cast loops use rtcIntersect8");
// the geometry id of the one geometry in each Embree scene
constexpr unsigned kSceneGeometry = 0;
// an obstacle's bounding box is grown by this much against float rounding (m)
constexpr double kBoxMargin = 0.01;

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

void addMesh(RTCDevice device, RTCScene scene, const TriangleMesh& mesh,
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
}

// a grid ground as Embree quads: half the primitives of its triangles and ~6% faster rays. Quad
// (v0, v1, v2, v3) is split along v1-v3, so v1 = (ix, iy) and v3 = (ix + 1, iy + 1) give
// HeightGrid's diagonal.
void addGrid(RTCDevice device, RTCScene scene, const HeightGrid& g, unsigned id) {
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
      rh.ray.tfar[k] = prior ? std::min(prior[r].range, max_range) : max_range;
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
  // writes the lanes that hit into hits[] as `target` (each scene holds one geometry); a hit is
  // nearer than what was there, since tfar began at it
  void store(const int* rays, int first, int m, RayHit* hits, int16_t target) const {
    for (int k = 0; k < m; ++k) {
      const int r = index(rays, first, k);
      if (rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) hits[r] = {rh.ray.tfar[k], target};
    }
  }
};

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene ground = nullptr;
  // per obstacle: its face planes when it is convex (ConvexSolid), else an Embree scene of its own
  std::vector<std::optional<ConvexSolid>> convex;
  std::vector<RTCScene> each_obstacle;  // null for the convex ones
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
  impl_->device = rtcNewDevice(kDeviceConfig);
  if (!impl_->device) throw std::runtime_error("embree: rtcNewDevice failed");
  // one geometry per scene, always id 0: Embree sizes a scene's geometry table by the largest
  // id in it, so ids counting up across the obstacles' own scenes cost memory quadratic in their
  // number (20,000 obstacles: 6 GB). The cast functions know which target a scene is.
  impl_->ground = impl_->newScene();
  if (terrain.grid)
    addGrid(impl_->device, impl_->ground, *terrain.grid, kSceneGeometry);
  else
    addMesh(impl_->device, impl_->ground, terrain.ground, Eigen::Isometry3d::Identity(),
            kSceneGeometry);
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
    if (!impl_->convex.back()) {
      own = impl_->newScene();
      addMesh(impl_->device, own, ob.mesh, ob.pose, kSceneGeometry);
      rtcCommitScene(own);
    }
    impl_->each_obstacle.push_back(own);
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
    const FlushDenormals ftz;
    for (int k = first; k < packets; k += threads_) {
      const int i0 = k * kPacket;
      const int m = std::min(kPacket, n - i0);
      Packet p(origin, dirs, nullptr, i0, m, max_range, hits);
      p.intersect(impl_->ground);
      p.store(nullptr, i0, m, hits, kGroundTarget);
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
    p.store(rays, i0, m, hits, static_cast<int16_t>(index + kFirstObstacleTarget));
  }
}

}  // namespace hapsim::engine
