#include "engine/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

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
// (about 15% faster than single rays here; 4 and 16 were slower than 8)
static_assert(RayCaster::kPacket == 8, "castFan uses rtcIntersect8");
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

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene ground = nullptr;
  RTCScene obstacles = nullptr;  // null when the terrain has none
  ~Impl() {
    if (obstacles) rtcReleaseScene(obstacles);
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
  impl_->device = rtcNewDevice(kDeviceConfig);
  if (!impl_->device) throw std::runtime_error("embree: rtcNewDevice failed");
  // geometry id = target id: the ground is 0, obstacle i is i + 1
  impl_->ground = impl_->newScene();
  addMesh(impl_->device, impl_->ground, terrain.ground, Eigen::Isometry3d::Identity(),
          kGroundTarget);
  rtcCommitScene(impl_->ground);
  triangles_ = static_cast<int64_t>(terrain.ground.triangles.size());
  if (!terrain.obstacles.empty()) {
    impl_->obstacles = impl_->newScene();
    for (size_t i = 0; i < terrain.obstacles.size(); ++i) {
      const Obstacle& ob = terrain.obstacles[i];
      addMesh(impl_->device, impl_->obstacles, ob.mesh, ob.pose,
              static_cast<unsigned>(i + kFirstObstacleTarget));
      triangles_ += static_cast<int64_t>(ob.mesh.triangles.size());
      Eigen::AlignedBox3d box;
      for (const auto& v : ob.mesh.vertices) box.extend(ob.pose * v.cast<double>());
      box.min().array() -= kBoxMargin;
      box.max().array() += kBoxMargin;
      boxes_.push_back(box);
    }
    rtcCommitScene(impl_->obstacles);
  }
  if (const RTCError e = rtcGetDeviceError(impl_->device); e != RTC_ERROR_NONE)
    throw std::runtime_error("embree: scene build failed, error " + std::to_string(e));
}

RayCaster::~RayCaster() = default;

RayHit RayCaster::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                       float max_range) const {
  RayHit hit;
  castFan(origin, &dir, 1, max_range, &hit);
  return hit;
}

void RayCaster::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("RayCaster: threads must be >= 1");
  threads_ = threads;
}

void RayCaster::castFan(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int n,
                        float max_range, RayHit* hits, const float* obstacle_min_range) const {
  // chunks start on packet boundaries, so every packet (and so every answer) is the same
  // whatever the thread count
  const int packets = (n + kPacket - 1) / kPacket;
  const int per_thread = (packets + threads_ - 1) / threads_;
  std::vector<std::thread> workers;
  for (int t = 1; t < threads_; ++t) {
    const int begin = std::min(n, t * per_thread * kPacket);
    const int end = std::min(n, (t + 1) * per_thread * kPacket);
    if (begin < end)
      workers.emplace_back([=, this] {
        castPackets(origin, dirs, begin, end, max_range, hits, obstacle_min_range);
      });
  }
  castPackets(origin, dirs, 0, std::min(n, per_thread * kPacket), max_range, hits,
              obstacle_min_range);
  for (std::thread& w : workers) w.join();
}

void RayCaster::castPackets(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int begin,
                            int end, float max_range, RayHit* hits,
                            const float* obstacle_min_range) const {
  const FlushDenormals ftz;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (int i0 = begin; i0 < end; i0 += kPacket) {
    const int m = std::min(kPacket, end - i0);
    alignas(32) int valid[kPacket];
    RTCRayHit8 rh;
    for (int k = 0; k < kPacket; ++k) {
      valid[k] = k < m ? -1 : 0;
      const Eigen::Vector3f& d = dirs[i0 + std::min(k, m - 1)];
      rh.ray.org_x[k] = origin.x(), rh.ray.org_y[k] = origin.y(), rh.ray.org_z[k] = origin.z();
      rh.ray.dir_x[k] = d.x(), rh.ray.dir_y[k] = d.y(), rh.ray.dir_z[k] = d.z();
      rh.ray.tnear[k] = 0.0f;
      rh.ray.tfar[k] = max_range;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = ~0u;
      rh.ray.id[k] = 0;
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    // the ground hit shortens tfar, so the obstacle pass only looks in front of it
    rtcIntersect8(valid, impl_->ground, &context, &rh);
    bool obstacles = impl_->obstacles != nullptr;
    if (obstacles && obstacle_min_range) {
      obstacles = false;
      for (int k = 0; k < m; ++k)
        obstacles = obstacles || obstacle_min_range[i0 + k] < rh.ray.tfar[k];
    }
    if (obstacles) rtcIntersect8(valid, impl_->obstacles, &context, &rh);
    for (int k = 0; k < m; ++k) {
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID)
        hits[i0 + k] = {std::numeric_limits<float>::infinity(), kNoTarget};
      else
        hits[i0 + k] = {rh.ray.tfar[k], static_cast<int16_t>(rh.hit.geomID[k])};
    }
  }
}

}  // namespace hapsim::engine
