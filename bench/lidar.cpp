// bench lidar: our Embree LiDAR scan vs the same rays cast one by one through Bullet's
// btCollisionWorld::rayTest on the BVH mesh (Bullet's fastest path), side by side in one run,
// plus the elevation map's integration time per scan. Default: the hills and forest assets.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "bench/shared/sensing.h"
#include "core/thread_cpu.h"
#include "core/stats.h"
#include "core/units.h"
#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/terrain_io.h"
#include "engine/world.h"

namespace hapsim::bench {

namespace {

using Clock = std::chrono::steady_clock;

// what docs/sensing.md asks of the LiDAR
constexpr double kTargetSpeedup = 10.0;
constexpr double kTargetAgreeFraction = 0.999;
constexpr double kAgreeToleranceM = 1e-3;
// sensor positions: fractions of the terrain's xy extent, a few mm off any grid line
constexpr double kPositions[][2] = {{0.501, 0.5013},  {0.2503, 0.2507}, {0.7504, 0.3006},
                                    {0.2208, 0.7302}, {0.7001, 0.7509}, {0.5302, 0.1509}};
// the body tilts at each position (roll, pitch, deg) so the mount's tilt is exercised too
constexpr double kTiltDeg = 4.0;
// an obstacle's box grown by this much keeps a sensor position out of trees (m)
constexpr double kObstacleClearanceM = 0.5;
constexpr double kNudgeM = 0.7;
constexpr int kMaxNudges = 20;

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// times one call twice: this thread's CPU time (what the ratios use: on a shared machine it
// leaves out the time other processes held the core) and wall time
struct Timer {
  Clock::time_point wall0 = Clock::now();
  double cpu0 = threadCpuMs();
  double cpuMs() const { return threadCpuMs() - cpu0; }
  double wallMs() const { return ms(wall0, Clock::now()); }
};

double median(std::vector<double> v) { return quantileAtIndex(std::move(v), 0.5); }

bool insideObstacle(const engine::Terrain& t, const Eigen::Vector3d& p) {
  for (const auto& ob : t.obstacles) {
    Eigen::AlignedBox3d box;
    for (const auto& v : ob.mesh.vertices) box.extend(ob.pose * v.cast<double>());
    box.min().array() -= kObstacleClearanceM;
    box.max().array() += kObstacleClearanceM;
    if (box.contains(p)) return true;
  }
  return false;
}

// the sensor poses the bench scans from on this terrain
std::vector<Eigen::Isometry3d> sensorPoses(const engine::Terrain& t) {
  const Eigen::AlignedBox2d ext = groundExtent(t);
  std::vector<Eigen::Isometry3d> poses;
  int k = 0;
  for (const auto& f : kPositions) {
    double x = ext.min().x() + f[0] * ext.sizes().x();
    const double y = ext.min().y() + f[1] * ext.sizes().y();
    Eigen::Vector3d p = sensorPosition(t, x, y);
    for (int i = 1; i < kMaxNudges && insideObstacle(t, p); ++i) {
      x += kNudgeM;
      p = sensorPosition(t, x, y);
    }
    const double yaw = 2.0 * M_PI * k / std::size(kPositions);
    const double tilt = degToRad(kTiltDeg) * (k % 2 ? 1 : -1);
    poses.push_back(sensorPose(p, yaw, tilt, 0.5 * tilt));
    ++k;
  }
  return poses;
}

nlohmann::json benchTerrain(const std::string& path, const LidarOptions& o) {
  const engine::Terrain terrain = engine::loadTerrain(path);
  const engine::LidarDef def = o.sensor == "os32" ? engine::os32() : engine::vlp16();
  const engine::Lidar lidar(def);

  const auto b0 = Clock::now();
  engine::RayCaster caster(terrain);
  const auto b1 = Clock::now();
  engine::World world;
  setMeshTerrain(world, terrain);

  const engine::ElevationMapDef map_def;
  const double clip = 0.5 * std::hypot(map_def.width, map_def.height);
  engine::ElevationMap map(map_def, Eigen::Vector2d::Zero());

  std::vector<double> scan_ms, scan_wall_ms, scan2_wall_ms, clip_ms, bullet_ms, bullet_wall_ms,
      integrate_ms;
  engine::ScanAgreement total;
  long hits = 0;
  engine::LidarScan ours, ref, clipped;
  for (const Eigen::Isometry3d& pose : sensorPoses(terrain)) {
    lidar.scan(caster, pose, ours);  // warm-up
    map.move(pose.translation().head<2>());
    // interleaved, so both sides see the same machine load
    for (int i = 0; i < o.repeats; ++i) {
      Timer t;
      lidar.scan(caster, pose, ours);
      scan_ms.push_back(t.cpuMs());
      scan_wall_ms.push_back(t.wallMs());
      // the same scan split over two threads (wall time: CPU time would add both threads)
      caster.setThreads(2);
      t = Timer();
      lidar.scan(caster, pose, clipped);
      scan2_wall_ms.push_back(t.wallMs());
      caster.setThreads(1);
      t = Timer();
      lidar.scan(caster, pose, clipped, nullptr, clip);
      clip_ms.push_back(t.cpuMs());
      t = Timer();
      map.integrate(ours.points);
      integrate_ms.push_back(t.cpuMs());
      if (i < o.bullet_repeats) {
        t = Timer();
        lidar.scanBullet(world.bullet(), pose, ref);
        bullet_ms.push_back(t.cpuMs());
        bullet_wall_ms.push_back(t.wallMs());
      }
    }
    const engine::ScanAgreement a = engine::compareScans(ours, ref, kAgreeToleranceM);
    total.rays += a.rays;
    total.agree += a.agree;
    total.only_a += a.only_a;
    total.only_b += a.only_b;
    total.max_abs_diff = std::max(total.max_abs_diff, a.max_abs_diff);
    hits += ours.returns();
  }
  const double scan = median(scan_ms), bullet = median(bullet_ms);
  return {{"terrain", path},
          {"triangles", caster.triangles()},
          {"obstacles", terrain.obstacles.size()},
          {"positions", std::size(kPositions)},
          {"rays", lidar.rays()},
          {"build_ms", ms(b0, b1)},
          {"scan_ms", scan},
          {"bullet_scan_ms", bullet},
          {"scan_wall_ms", median(scan_wall_ms)},
          {"bullet_scan_wall_ms", median(bullet_wall_ms)},
          {"scan_two_threads_wall_ms", median(scan2_wall_ms)},
          {"speedup_two_threads", median(bullet_wall_ms) / median(scan2_wall_ms)},
          {"speedup", scan > 0 ? bullet / scan : 0.0},
          {"agree_fraction", total.fraction()},
          {"max_abs_diff_m", total.max_abs_diff},
          {"only_ours", total.only_a},
          {"only_bullet", total.only_b},
          {"hit_fraction", static_cast<double>(hits) / total.rays},
          {"clip_range_m", clip},
          {"scan_clipped_ms", median(clip_ms)},
          {"map_integrate_ms", median(integrate_ms)}};
}

}  // namespace

Result benchLidar(const LidarOptions& o) {
  nlohmann::json terrains = nlohmann::json::array();
  double worst_speedup = INFINITY, worst_agree = 1, worst_diff = 0, worst_scan = 0,
         worst_bullet = 0;
  double worst_integrate = 0, worst_hit = 1;
  for (const std::string& p : o.terrains) {
    const nlohmann::json r = benchTerrain(p, o);
    if (!o.quiet)
      std::fprintf(stderr,
                   "%s: scan %.2f ms, bullet %.1f ms, speedup %.1fx, agree %.5f, map %.3f ms\n",
                   p.c_str(), r["scan_ms"].get<double>(), r["bullet_scan_ms"].get<double>(),
                   r["speedup"].get<double>(), r["agree_fraction"].get<double>(),
                   r["map_integrate_ms"].get<double>());
    worst_speedup = std::min(worst_speedup, r["speedup"].get<double>());
    worst_agree = std::min(worst_agree, r["agree_fraction"].get<double>());
    worst_diff = std::max(worst_diff, r["max_abs_diff_m"].get<double>());
    worst_scan = std::max(worst_scan, r["scan_ms"].get<double>());
    worst_bullet = std::max(worst_bullet, r["bullet_scan_ms"].get<double>());
    worst_integrate = std::max(worst_integrate, r["map_integrate_ms"].get<double>());
    worst_hit = std::min(worst_hit, r["hit_fraction"].get<double>());
    terrains.push_back(r);
  }
  const engine::Lidar lidar(o.sensor == "os32" ? engine::os32() : engine::vlp16());
  const nlohmann::json j = {{"bench", "lidar"},
                            {"sensor", o.sensor},
                            {"rays", lidar.rays()},
                            {"repeats", o.repeats},
                            {"bullet_repeats", o.bullet_repeats},
                            {"timing", "median thread CPU time per scan (wall time in *_wall_ms)"},
                            {"terrains", terrains},
                            // worst case over the terrains
                            {"scan_ms", worst_scan},
                            {"bullet_scan_ms", worst_bullet},
                            {"speedup", worst_speedup},
                            {"agree_fraction", worst_agree},
                            {"max_abs_diff_m", worst_diff},
                            {"hit_fraction", worst_hit},
                            {"map_integrate_ms", worst_integrate},
                            {"target_speedup", kTargetSpeedup},
                            {"target_agree_fraction", kTargetAgreeFraction},
                            {"agree_tolerance_m", kAgreeToleranceM}};
  return {j, ""};
}

}  // namespace hapsim::bench
