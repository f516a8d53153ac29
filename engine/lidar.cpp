#include "engine/lidar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <thread>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/fp_env.h"

namespace hapsim::engine {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// the obstacle cull's height test is widened by this much against rounding (m)
constexpr double kCullMargin = 0.01;

// OS-32-like: 32 channels over a 45 deg vertical field, 120 m
constexpr int kOs32Beams = 32;
constexpr double kOs32HalfFovDeg = 22.5;
constexpr double kOs32RangeMax = 120.0;

// Bullet's closest-hit callback, skipping objects the caller names (the vehicle's own bodies)
struct SkippingRayCallback : btCollisionWorld::ClosestRayResultCallback {
  SkippingRayCallback(const btVector3& from, const btVector3& to,
                      const std::function<bool(const btCollisionObject*)>& skip)
      : ClosestRayResultCallback(from, to), skip_(skip) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (skip_ && skip_(static_cast<const btCollisionObject*>(proxy->m_clientObject))) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  const std::function<bool(const btCollisionObject*)>& skip_;
};

// slab test: does origin + t dir meet the box for some t in [0, t_end]?
bool meetsBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& dir, double t_end) {
  double t0 = 0, t1 = t_end;
  for (int k = 0; k < 3; ++k) {
    if (dir[k] == 0) {
      if (origin[k] < box.min()[k] || origin[k] > box.max()[k]) return false;
      continue;
    }
    double ta = (box.min()[k] - origin[k]) / dir[k], tb = (box.max()[k] - origin[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

LidarDef vlp16() { return LidarDef{}; }

LidarDef os32(int azimuth_steps) {
  LidarDef d;
  d.beams = kOs32Beams;
  d.vertical_min_deg = -kOs32HalfFovDeg;
  d.vertical_max_deg = kOs32HalfFovDeg;
  d.azimuth_steps = azimuth_steps;
  d.range_max = kOs32RangeMax;
  return d;
}

void validate(const LidarDef& d, const std::string& where) {
  auto fail = [&](const char* field, double value, const char* expected) {
    char num[32];
    std::snprintf(num, sizeof num, "%g", value);
    throw InputError(where + "." + field + " = " + num + ": expected " + expected);
  };
  if (d.beams < 1) fail("beams", d.beams, "at least 1");
  if (!d.vertical_deg.empty() && static_cast<int>(d.vertical_deg.size()) != d.beams)
    fail("vertical_deg", static_cast<double>(d.vertical_deg.size()), "one angle per beam");
  for (double a : d.vertical_deg)
    if (!(a > -90 && a < 90)) fail("vertical_deg", a, "angles in (-90, 90) deg");
  if (!(d.vertical_min_deg > -90 && d.vertical_min_deg < 90))
    fail("vertical_min_deg", d.vertical_min_deg, "a value in (-90, 90) deg");
  if (!(d.vertical_max_deg >= d.vertical_min_deg && d.vertical_max_deg < 90))
    fail("vertical_max_deg", d.vertical_max_deg, "vertical_min_deg <= value < 90 deg");
  if (d.azimuth_steps < 1) fail("azimuth_steps", d.azimuth_steps, "at least 1");
  if (!(d.rate_hz > 0) || !std::isfinite(d.rate_hz))
    fail("rate_hz", d.rate_hz, "a finite value > 0");
  if (!(d.range_min >= 0)) fail("range_min", d.range_min, "a value >= 0 m");
  if (!(d.range_max > d.range_min) || !std::isfinite(d.range_max))
    fail("range_max", d.range_max, "a finite value > range_min");
  if (!(d.range_noise_sigma >= 0) || !std::isfinite(d.range_noise_sigma))
    fail("range_noise_sigma", d.range_noise_sigma, "a finite value >= 0 m");
  if (!(d.dropout >= 0 && d.dropout <= 1)) fail("dropout", d.dropout, "a probability in [0, 1]");
}

double gaussian(Rng& rng) {
  // 1 - u lies in (0, 1], so the log is finite
  const double u1 = 1.0 - rng.uniform();
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

Lidar::Lidar(const LidarDef& def) : def_(def) {
  validate(def_, "lidar");
  for (int b = 0; b < def_.beams; ++b) {
    const double t = def_.beams == 1 ? 0.5 : static_cast<double>(b) / (def_.beams - 1);
    elevation_deg_.push_back(def_.vertical_deg.empty()
                                 ? def_.vertical_min_deg +
                                       t * (def_.vertical_max_deg - def_.vertical_min_deg)
                                 : def_.vertical_deg[b]);
  }
  for (double e : elevation_deg_) tan_elevation_.push_back(std::tan(e * kDegToRad));
  dirs_.reserve(static_cast<size_t>(def_.beams) * def_.azimuth_steps);
  for (int b = 0; b < def_.beams; ++b) {
    for (int a = 0; a < def_.azimuth_steps; ++a) {
      const double az = 2.0 * kPi * a / def_.azimuth_steps;
      const double el = elevation_deg_[b] * kDegToRad;
      dirs_.push_back(
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el))
              .cast<float>());
    }
  }
  world_dirs_.resize(dirs_.size());
  hits_.resize(dirs_.size());
}

void Lidar::scan(const RayCaster& caster, const Eigen::Isometry3d& sensor_pose, LidarScan& out,
                 Rng* rng, double max_range) const {
  const Eigen::Matrix3f rot = sensor_pose.linear().cast<float>();
  for (size_t r = 0; r < dirs_.size(); ++r) world_dirs_[r] = rot * dirs_[r];
  const Eigen::Vector3f origin = sensor_pose.translation().cast<float>();
  const float reach = static_cast<float>(std::min(def_.range_max, max_range));
  // obstacles first: their hits (cheap, ConvexSolid) end rays before the ground's BVH walk
  std::fill(hits_.begin(), hits_.end(), RayHit::miss());
  castObstacles(caster, sensor_pose, reach);
  caster.castGround(origin, world_dirs_.data(), rays(), reach, hits_.data());
  out.sensor_pose = sensor_pose;
  out.reach = reach;
  finish(out, rng);
}

void Lidar::castObstacles(const RayCaster& caster, const Eigen::Isometry3d& sensor_pose,
                          float reach) const {
  // Obstacles are dealt to the caster's threads by index (i % threads). Thread 0 works on hits_
  // in place, every other thread on its own copy of the ground hits; the copies are merged by
  // the nearest hit, ties to the lower obstacle, which is what one thread taking the obstacles in
  // order gives. So the answers do not depend on the thread count.
  const auto& boxes = caster.obstacleBoxes();
  const int threads = std::min<int>(caster.threads(), static_cast<int>(boxes.size()));
  if (threads <= 1) {
    for (size_t i = 0; i < boxes.size(); ++i)
      castObstacle(caster, static_cast<int>(i), sensor_pose, reach, hits_, candidates_);
    return;
  }
  std::vector<std::vector<RayHit>> copies(static_cast<size_t>(threads - 1), hits_);
  const auto work = [&](int t, std::vector<RayHit>& hits) {
    if (t > 0) pinFloatingPoint();
    std::vector<int> candidates;
    for (size_t i = static_cast<size_t>(t); i < boxes.size(); i += static_cast<size_t>(threads))
      castObstacle(caster, static_cast<int>(i), sensor_pose, reach, hits, candidates);
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work, t, std::ref(copies[t - 1]));
  work(0, hits_);
  for (std::thread& w : workers) w.join();
  for (const std::vector<RayHit>& copy : copies)
    for (size_t r = 0; r < hits_.size(); ++r) {
      const RayHit& h = copy[r];
      if (h.range < hits_[r].range || (h.range == hits_[r].range && h.target < hits_[r].target))
        hits_[r] = h;
    }
}

void Lidar::castObstacle(const RayCaster& caster, int index, const Eigen::Isometry3d& sensor_pose,
                         float reach, std::vector<RayHit>& hits,
                         std::vector<int>& candidates) const {
  // Obstacle `index` is tried only with the rays that can meet it. A ray that meets an obstacle
  // meets its bounding box; in the sensor frame, the box corners' xy projection spans azimuths
  // [phi + lo, phi + hi] and lies no nearer than rho (the distance to the corners' 2D box). A hit
  // at range t has horizontal distance t cos(e) >= rho, so t >= rho: rays whose ground hit is
  // nearer are done. And beam e is at height rho tan(e) there, rising (or falling) further out,
  // so it can only meet the box if that does not already lie above (below) the corners' z range.
  // Rays that pass those cheap tests get an exact slab test against the box. Each test is
  // conservative (the boxes carry a 1 cm margin), so the answers are castFan()'s.
  const int steps = def_.azimuth_steps;
  const double step = 2.0 * kPi / steps;
  const Eigen::Vector3d origin = sensor_pose.translation();
  const Eigen::AlignedBox3d& box = caster.obstacleBoxes()[static_cast<size_t>(index)];
  if (box.exteriorDistance(origin) > reach) return;
  const Eigen::Isometry3d world_to_sensor = sensor_pose.inverse();
  Eigen::AlignedBox3d local;
  Eigen::Vector2d corner[8];
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c =
        world_to_sensor * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    local.extend(c);
    corner[k] = c.head<2>();
  }
  const Eigen::AlignedBox2d flat(local.min().head<2>(), local.max().head<2>());
  const double rho = flat.exteriorDistance(Eigen::Vector2d::Zero());
  int a0 = 0, a1 = steps - 1;  // every azimuth unless the box is clearly to one side
  if (rho > 0) {
    const Eigen::Vector2d mid = flat.center();
    const double phi = std::atan2(mid.y(), mid.x());
    double lo = 0, hi = 0;
    for (const Eigen::Vector2d& c : corner) {
      const double d = std::remainder(std::atan2(c.y(), c.x()) - phi, 2.0 * kPi);
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    // the boxes' 1 cm margin dwarfs the rounding of a ray's azimuth (~1e-7 rad)
    if (hi - lo < kPi / 2) {
      a0 = static_cast<int>(std::floor((phi + lo) / step));
      a1 = static_cast<int>(std::ceil((phi + hi) / step));
    }
  }
  const float near = static_cast<float>(rho);
  candidates.clear();
  for (int b = 0; b < def_.beams; ++b) {
    const double z = rho * tan_elevation_[b];
    const bool above = elevation_deg_[b] > 0 && z > local.max().z() + kCullMargin;
    const bool below = elevation_deg_[b] < 0 && z < local.min().z() - kCullMargin;
    if (rho > 0 && (above || below)) continue;
    for (int a = a0; a <= a1; ++a) {
      const int r = b * steps + ((a % steps) + steps) % steps;
      const double t_end = std::min(hits[r].range, reach);
      if (t_end > near && meetsBox(box, origin, world_dirs_[r].cast<double>(), t_end))
        candidates.push_back(r);
    }
  }
  caster.castObstacle(index, origin.cast<float>(), world_dirs_.data(), candidates.data(),
                      static_cast<int>(candidates.size()), reach, hits.data());
}

void Lidar::scanBullet(const btCollisionWorld& world, const Eigen::Isometry3d& sensor_pose,
                       LidarScan& out, const std::function<bool(const btCollisionObject*)>& skip,
                       double max_range) const {
  const Eigen::Matrix3f rot = sensor_pose.linear().cast<float>();
  const Eigen::Vector3f origin = sensor_pose.translation().cast<float>();
  const float reach = static_cast<float>(std::min(def_.range_max, max_range));
  const btVector3 from(origin.x(), origin.y(), origin.z());
  for (size_t r = 0; r < dirs_.size(); ++r) {
    world_dirs_[r] = rot * dirs_[r];
    const Eigen::Vector3f end = origin + reach * world_dirs_[r];
    const btVector3 to(end.x(), end.y(), end.z());
    SkippingRayCallback cb(from, to, skip);
    world.rayTest(from, to, cb);
    hits_[r] = cb.hasHit() ? RayHit{cb.m_closestHitFraction * reach, kGroundTarget}
                           : RayHit{std::numeric_limits<float>::infinity(), kNoTarget};
  }
  out.sensor_pose = sensor_pose;
  out.reach = reach;
  finish(out, nullptr);
}

void Lidar::finish(LidarScan& out, Rng* rng) const {
  const int n = rays();
  out.range.assign(n, kNaN);
  out.target.assign(n, kNoTarget);
  out.points.clear();
  out.open.assign(n, 0);
  const bool noisy = def_.range_noise_sigma > 0 || def_.dropout > 0;
  if (noisy && !rng) throw std::invalid_argument("Lidar::scan: noise or dropout needs an rng");
  const Eigen::Vector3f origin = out.sensor_pose.translation().cast<float>();
  const float range_min = static_cast<float>(def_.range_min);
  for (int r = 0; r < n; ++r) {
    if (hits_[r].target == kNoTarget) {
      out.open[r] = 1;
      continue;
    }
    if (hits_[r].range < range_min) continue;  // too close: lost
    float range = hits_[r].range;
    if (def_.dropout > 0 && rng->uniform() < def_.dropout) continue;
    if (def_.range_noise_sigma > 0) {
      range = static_cast<float>(range + def_.range_noise_sigma * gaussian(*rng));
      if (range < range_min) continue;
    }
    out.range[r] = range;
    out.target[r] = hits_[r].target;
    out.points.push_back(origin + range * world_dirs_[r]);
  }
}

void freeSpaceUnderReturns(const Lidar& lidar, const LidarScan& scan, double lateral_tolerance,
                           std::vector<float>& out) {
  constexpr float kNone = std::numeric_limits<float>::infinity();
  out.assign(scan.points.size(), kNone);
  const int rays = lidar.rays(), beams = lidar.def().beams;
  if (beams <= 1 || static_cast<int>(scan.range.size()) != rays ||
      static_cast<int>(scan.open.size()) != rays)
    return;
  const int steps = rays / beams;
  // beams from the lowest elevation up (an explicit vertical_deg list may come in any order)
  std::vector<int> order(beams);
  for (int b = 0; b < beams; ++b) order[b] = b;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return lidar.beamElevationDeg(a) < lidar.beamElevationDeg(b);
  });
  // the index of each ray's point: points are stored in ray order, returns only
  std::vector<int> point_of(rays, -1);
  for (int r = 0, i = 0; r < rays; ++r)
    if (!std::isnan(scan.range[r])) point_of[r] = i++;

  const Eigen::Matrix3d rot = scan.sensor_pose.linear();
  const Eigen::Vector3d o = scan.sensor_pose.translation();
  const double tol = lateral_tolerance;
  // one column's returns: horizontal unit direction, horizontal reach and climb per metre
  struct Ray {
    Eigen::Vector2d u;
    double reach, dz;
  };
  std::vector<Ray> below;
  below.reserve(beams);
  for (int a = 0; a < steps; ++a) {
    below.clear();
    double max_reach = 0;
    for (int b : order) {
      const int r = b * steps + a;
      const bool open = scan.open[r] != 0;
      if (point_of[r] < 0 && !open) continue;  // lost (dropout, too close): says nothing
      const Eigen::Vector3d d = rot * lidar.direction(r).cast<double>();
      const double h = d.head<2>().norm();
      if (h < 1e-6) continue;  // straight up or down: passes over no other position
      const double reach = (open ? scan.reach : scan.range[r]) * h;
      // a lower ray that ended beyond this return's horizontal distance may have passed under it
      if (!open && max_reach > reach - tol) {
        const Eigen::Vector3f& p = scan.points[point_of[r]];
        const Eigen::Vector2d rel = p.head<2>().cast<double>() - o.head<2>();
        float& low = out[point_of[r]];
        for (const Ray& q : below) {
          const double along = rel.dot(q.u);
          if (along > q.reach - tol || along <= 0) continue;  // it must end beyond the return
          const double lateral = std::abs(rel.x() * q.u.y() - rel.y() * q.u.x());
          if (lateral > tol) continue;
          low = std::min(low, static_cast<float>(o.z() + along * q.dz));
        }
      }
      below.push_back({d.head<2>() / h, reach, d.z() / h});
      max_reach = std::max(max_reach, reach);
    }
  }
}

ScanAgreement compareScans(const LidarScan& a, const LidarScan& b, double tolerance) {
  ScanAgreement s;
  s.rays = static_cast<int>(std::min(a.range.size(), b.range.size()));
  for (int r = 0; r < s.rays; ++r) {
    const bool ha = !std::isnan(a.range[r]), hb = !std::isnan(b.range[r]);
    if (ha && hb) {
      const double d = std::abs(static_cast<double>(a.range[r]) - b.range[r]);
      s.max_abs_diff = std::max(s.max_abs_diff, d);
      if (d <= tolerance) ++s.agree;
    } else if (ha) {
      ++s.only_a;
    } else if (hb) {
      ++s.only_b;
    } else {
      ++s.agree;
    }
  }
  return s;
}

}  // namespace hapsim::engine
