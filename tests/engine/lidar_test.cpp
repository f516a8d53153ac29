// Lidar: agreement with Bullet's rayTest on the shipped assets, never seeing the vehicle, the
// obstacle cull, presets, and deterministic noise and dropout.

#include <gtest/gtest.h>

#include <cmath>

#include "bench/shared/sensing.h"
#include "core/input_error.h"
#include "core/units.h"
#include "engine/lidar.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_shape.h"
#include "engine/vehicle_sim.h"
#include "engine/world.h"
#include "tests/engine/sensing_test_util.h"

namespace hapsim::engine {
namespace {

constexpr double kAgreeTolerance = 1e-3;  // m (docs/sensing.md)
constexpr double kAgreeFraction = 0.999;

// the LiDAR on its mount above (x, y), as the LiDAR bench places it (bench/shared/sensing.h)
Eigen::Isometry3d poseAt(const Terrain& t, double x, double y, double yaw, double tilt_deg) {
  return bench::sensorPose(bench::sensorPosition(t, x, y), yaw, degToRad(tilt_deg));
}

// our scan vs the same rays through btCollisionWorld::rayTest on a BVH-mesh world
void expectAgreesWithBullet(const std::string& asset) {
  const Terrain terrain = loadTerrain(test::assetFile(asset));
  const RayCaster caster(terrain);
  World world;
  bench::setMeshTerrain(world, terrain);
  const Lidar lidar;
  const double where[][3] = {{0.37, 0.51, 0.3}, {-6.03, 4.02, 2.0}, {5.02, -7.01, 4.1}};
  for (const auto& w : where) {
    const Eigen::Isometry3d pose = poseAt(terrain, w[0], w[1], w[2], 3.0);
    LidarScan ours, ref;
    lidar.scan(caster, pose, ours);
    lidar.scanBullet(world.bullet(), pose, ref);
    const ScanAgreement a = compareScans(ours, ref, kAgreeTolerance);
    EXPECT_EQ(a.rays, 28800);
    EXPECT_GE(a.fraction(), kAgreeFraction)
        << asset << " at (" << w[0] << ", " << w[1] << "): only ours " << a.only_a
        << ", only Bullet " << a.only_b << ", max diff " << a.max_abs_diff << " m";
    EXPECT_GT(ours.returns(), 0.3 * a.rays);  // the rays do hit something
  }
}

TEST(Lidar, AgreesWithBulletOnHills) { expectAgreesWithBullet("terrain/hills.ply"); }
TEST(Lidar, AgreesWithBulletOnForest) { expectAgreesWithBullet("terrain/forest.glb"); }

// an L-shaped block (not convex: its notch is empty) standing on the ground at (x, y)
Obstacle lBlock(double x, double y) {
  Obstacle ob;
  ob.name = "l_block";
  const float outline[6][2] = {{0, 0}, {2, 0}, {2, 0.8f}, {0.8f, 0.8f}, {0.8f, 2}, {0, 2}};
  for (const auto& p : outline) {
    ob.mesh.vertices.emplace_back(p[0], p[1], -0.1f);
    ob.mesh.vertices.emplace_back(p[0], p[1], 1.5f);
  }
  for (uint32_t i = 0; i < 6; ++i) {
    const uint32_t a0 = 2 * i, a1 = a0 + 1, b0 = 2 * ((i + 1) % 6), b1 = b0 + 1;
    ob.mesh.triangles.push_back({a0, b0, b1});
    ob.mesh.triangles.push_back({a0, b1, a1});
  }
  // the caps: the L as four triangles around its inner corner (vertex 3)
  for (const auto& t : {std::array<uint32_t, 3>{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {3, 4, 5}}) {
    ob.mesh.triangles.push_back({2 * t[0], 2 * t[2], 2 * t[1]});
    ob.mesh.triangles.push_back({2 * t[0] + 1, 2 * t[1] + 1, 2 * t[2] + 1});
  }
  ob.pose = Eigen::Translation3d(x, y, 0.0) * Eigen::Isometry3d::Identity();
  return ob;
}

TEST(Lidar, ConvexAndNonConvexObstaclesAgreeWithBullet) {
  // the prism goes through its face planes (ConvexSolid), the L through Embree; a ray into the
  // L's notch must pass it, as it would not if the L were taken for its convex hull
  Terrain terrain = test::flatTerrain(20);
  terrain.obstacles.push_back(test::prism(-2.0, 1.5, 0.3, -0.1, 2.0, 10));
  terrain.obstacles.push_back(lBlock(1.0, 1.0));
  const RayCaster caster(terrain);
  World world;
  bench::setMeshTerrain(world, terrain);
  const Lidar lidar;
  int prism = 0, block = 0;
  for (const Eigen::Vector2d& at : {Eigen::Vector2d(0, 0), Eigen::Vector2d(5, 5)}) {
    const Eigen::Isometry3d pose = poseAt(terrain, at.x(), at.y(), 0.0, 0.0);
    LidarScan ours, ref;
    lidar.scan(caster, pose, ours);
    lidar.scanBullet(world.bullet(), pose, ref);
    const ScanAgreement a = compareScans(ours, ref, kAgreeTolerance);
    EXPECT_GE(a.fraction(), kAgreeFraction) << "only ours " << a.only_a << ", only Bullet "
                                            << a.only_b << ", max diff " << a.max_abs_diff << " m";
    for (int16_t t : ours.target)
      prism += t == kFirstObstacleTarget, block += t == kFirstObstacleTarget + 1;
  }
  EXPECT_GT(prism, 50);
  EXPECT_GT(block, 50);
  // from (5, 5) a level ray toward (1.8, 2.2) crosses the L's hull at 3.69 m and meets its inner
  // wall x = 1.8 at |(-3.2, -2.8)| = 4.25 m
  const Eigen::Vector3f origin = poseAt(terrain, 5.0, 5.0, 0.0, 0.0).translation().cast<float>();
  const RayHit notch = caster.cast(origin, Eigen::Vector3f(-3.2f, -2.8f, 0).normalized(), 50.0f);
  EXPECT_EQ(notch.target, kFirstObstacleTarget + 1);
  EXPECT_NEAR(notch.range, std::hypot(3.2, 2.8), 1e-3);
}

TEST(Lidar, ForestScanHitsTrees) {
  const Terrain terrain = loadTerrain(test::assetFile("terrain/forest.glb"));
  ASSERT_GT(terrain.obstacles.size(), 10u);
  const RayCaster caster(terrain);
  LidarScan s;
  Lidar().scan(caster, poseAt(terrain, 0.37, 0.51, 0, 0), s);
  int trees = 0;
  for (int16_t t : s.target) trees += t >= kFirstObstacleTarget;
  EXPECT_GT(trees, 100);
}

TEST(Lidar, ObstacleCullMatchesUnculledCast) {
  // the scan tries each obstacle only with the rays its bounding box allows; a plain castFan()
  // tries every ray against every obstacle: the answers must be the same
  const Terrain terrain = loadTerrain(test::assetFile("terrain/forest.glb"));
  const RayCaster caster(terrain);
  const Lidar lidar;
  const double where[][4] = {{-3.1, 2.2, 1.0, 6.0}, {8.3, -4.4, -2.0, -9.0}, {0.2, 12.1, 3.0, 0.0}};
  for (const auto& w : where) {
    const Eigen::Isometry3d pose = poseAt(terrain, w[0], w[1], w[2], w[3]);
    LidarScan culled;
    lidar.scan(caster, pose, culled);
    std::vector<Eigen::Vector3f> dirs(lidar.rays());
    for (int r = 0; r < lidar.rays(); ++r)
      dirs[r] = pose.linear().cast<float>() * lidar.direction(r);
    std::vector<RayHit> hits(lidar.rays());
    caster.castFan(pose.translation().cast<float>(), dirs.data(), lidar.rays(),
                   static_cast<float>(lidar.def().range_max), hits.data());
    int same = 0, trees = 0;
    for (int r = 0; r < lidar.rays(); ++r) {
      const bool kept = hits[r].target != kNoTarget && hits[r].range >= lidar.def().range_min;
      const float want = kept ? hits[r].range : std::nanf("");
      const int16_t target = kept ? hits[r].target : kNoTarget;
      same += ((std::isnan(want) && std::isnan(culled.range[r])) || want == culled.range[r]) &&
              target == culled.target[r];
      trees += target >= kFirstObstacleTarget;
    }
    EXPECT_EQ(same, lidar.rays());
    EXPECT_GT(trees, 100);
  }
}

TEST(Lidar, ThreadsGiveTheSameScan) {
  // the ground pass splits rays and the obstacle pass splits obstacles over the threads: every
  // ray's range and target must be the one-thread answer
  const Terrain terrain = loadTerrain(test::assetFile("terrain/forest.glb"));
  RayCaster caster(terrain);
  const Lidar lidar;
  const Eigen::Isometry3d pose = poseAt(terrain, 2.0, -1.0, 0.5, 0);
  LidarScan one;
  lidar.scan(caster, pose, one);
  int trees = 0;
  for (int16_t t : one.target) trees += t >= kFirstObstacleTarget;
  ASSERT_GT(trees, 100);
  for (int threads : {2, 3}) {
    caster.setThreads(threads);
    LidarScan many;
    lidar.scan(caster, pose, many);
    ASSERT_EQ(one.points.size(), many.points.size()) << threads << " threads";
    for (size_t i = 0; i < one.points.size(); ++i) ASSERT_EQ(one.points[i], many.points[i]);
    for (int r = 0; r < lidar.rays(); ++r) {
      ASSERT_EQ(one.target[r], many.target[r]) << "ray " << r << ", " << threads << " threads";
      ASSERT_TRUE((std::isnan(one.range[r]) && std::isnan(many.range[r])) ||
                  one.range[r] == many.range[r]);
    }
  }
}

TEST(Lidar, NeverHitsTheVehicle) {
  // the -15 deg beam from a 0.45 m mount crosses the 0.349 m chassis top about 0.38 m out, so a
  // Bullet ray in the sim world does hit the robot; ours must not
  const Terrain terrain = test::flatTerrain(30.0);
  TerrainCollisionOptions col;
  col.force_mesh = true;
  VehicleSim sim(terrain, defaultScout2(), {0.0, 0.0, 0.3}, {}, col);
  for (int i = 0; i < 240; ++i) sim.step();  // settle
  const Lidar lidar;
  const RayCaster caster(terrain);
  const Eigen::Isometry3d base = sim.vehicle().basePose();
  const Eigen::Isometry3d sensor = lidar.sensorPose(base);
  LidarScan ours, bullet_all, bullet_skip;
  lidar.scan(caster, sensor, ours);
  lidar.scanBullet(sim.world().bullet(), sensor, bullet_all);
  const Vehicle& v = sim.vehicle();
  lidar.scanBullet(sim.world().bullet(), sensor, bullet_skip,
                   [&v](const btCollisionObject* o) { return v.isPart(o); });
  const VehicleDef& d = v.def();
  auto onVehicle = [&](const LidarScan& s) {
    int n = 0;
    for (const Eigen::Vector3f& p : s.points) {
      const Eigen::Vector3d q = base.inverse() * p.cast<double>();
      n += std::abs(q.x()) < 0.5 * d.length + 0.02 && std::abs(q.y()) < 0.5 * d.width + 0.02 &&
           q.z() > 0.02 && q.z() < d.height + 0.02;
    }
    return n;
  };
  EXPECT_GT(onVehicle(bullet_all), 50);  // the robot is in reach of its own beams
  EXPECT_EQ(onVehicle(ours), 0);
  EXPECT_GE(compareScans(ours, bullet_skip, kAgreeTolerance).fraction(), kAgreeFraction);
}

TEST(Lidar, Presets) {
  const Lidar vlp(vlp16());
  EXPECT_EQ(vlp.rays(), 16 * 1800);
  EXPECT_DOUBLE_EQ(vlp.beamElevationDeg(0), -15.0);
  EXPECT_DOUBLE_EQ(vlp.beamElevationDeg(15), 15.0);
  EXPECT_DOUBLE_EQ(vlp.def().rate_hz, 10.0);
  const Lidar os(os32(2048));
  EXPECT_EQ(os.rays(), 32 * 2048);
  EXPECT_DOUBLE_EQ(os.beamElevationDeg(0), -22.5);
  EXPECT_DOUBLE_EQ(os.beamElevationDeg(31), 22.5);
  EXPECT_DOUBLE_EQ(os.def().range_max, 120.0);
  // ray r = beam * azimuth_steps + step; step 450 of 1800 looks along +y
  const Eigen::Vector3f d = vlp.direction(8 * 1800 + 450);
  EXPECT_NEAR(d.x(), 0.0, 1e-6);
  EXPECT_GT(d.y(), 0.99);
}

TEST(Lidar, MaxRangeClipsRays) {
  const Terrain terrain = loadTerrain(test::assetFile("terrain/hills.ply"));
  const RayCaster caster(terrain);
  const Lidar lidar;
  LidarScan full, clipped;
  const Eigen::Isometry3d pose = poseAt(terrain, 0.2, 0.3, 0, 0);
  lidar.scan(caster, pose, full);
  lidar.scan(caster, pose, clipped, nullptr, 8.0);
  int kept = 0;
  for (int r = 0; r < lidar.rays(); ++r) {
    if (!std::isnan(clipped.range[r])) {
      EXPECT_LE(clipped.range[r], 8.0f);
      EXPECT_EQ(clipped.range[r], full.range[r]);
      ++kept;
    } else if (!std::isnan(full.range[r])) {
      EXPECT_GT(full.range[r], 7.999f);
    }
  }
  EXPECT_GT(kept, 1000);
  EXPECT_LT(clipped.returns(), full.returns());
}

TEST(Lidar, NoiseAndDropoutAreSeededAndSized) {
  const Terrain terrain = test::flatTerrain(60.0);
  const RayCaster caster(terrain);
  LidarDef def;
  def.range_noise_sigma = 0.02;
  def.dropout = 0.1;
  const Lidar noisy(def), clean;
  const Eigen::Isometry3d pose(Eigen::Translation3d(0.013, 0.021, 0.45));
  LidarScan a, b, c, truth;
  Rng r1(7), r2(7), r3(8);
  noisy.scan(caster, pose, a, &r1);
  noisy.scan(caster, pose, b, &r2);
  noisy.scan(caster, pose, c, &r3);
  clean.scan(caster, pose, truth);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
  int differ = 0;
  for (int r = 0; r < noisy.rays(); ++r) differ += !(a.range[r] == c.range[r]);
  EXPECT_GT(differ, 1000);

  // dropout share near 0.1 and range error ~ N(0, 0.02^2) over the ~14k ground returns
  int returns = 0, dropped = 0;
  double sum = 0, sum2 = 0;
  for (int r = 0; r < noisy.rays(); ++r) {
    if (std::isnan(truth.range[r])) continue;
    ++returns;
    if (std::isnan(a.range[r])) {
      ++dropped;
      continue;
    }
    const double e = a.range[r] - truth.range[r];
    sum += e, sum2 += e * e;
  }
  ASSERT_GT(returns, 10000);
  const double p = static_cast<double>(dropped) / returns;
  EXPECT_NEAR(p, 0.1, 4 * std::sqrt(0.1 * 0.9 / returns));
  const int kept = returns - dropped;
  const double mean = sum / kept, sd = std::sqrt(sum2 / kept - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(kept));
  EXPECT_NEAR(sd, 0.02, 0.001);
  // no rng with noise asked for is a programming error, not a silent default
  EXPECT_THROW(noisy.scan(caster, pose, a), std::invalid_argument);
}

TEST(Lidar, BadDefinitionNamesTheField) {
  LidarDef d;
  d.dropout = 1.5;
  try {
    validate(d, "scenario.lidar");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.lidar.dropout = 1.5"), std::string::npos)
        << e.what();
  }
  d = LidarDef{};
  d.vertical_deg = {1.0, 2.0};  // 16 beams
  EXPECT_THROW(validate(d, "lidar"), InputError);
  d = LidarDef{};
  d.range_max = 0.1;  // below range_min
  EXPECT_THROW(Lidar{d}, InputError);
}

// The free space a scan shows under its returns is never below the ground: on hills.ply with a
// canopy over each pose's slope, the sensor tilted, a return's free space lies above the terrain
// under it (within what the lateral tolerance allows on these slopes). Bare hills show none: no
// ray passes under the ground.
TEST(Lidar, FreeSpaceUnderReturnsIsNeverBelowTheGround) {
  Terrain terrain = loadTerrain(test::assetFile("terrain/hills.ply"));
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(3.4, 3.5), Eigen::Vector2d(-9.0, 6.0)}) {
    const double z = groundHeight(terrain, c.x(), c.y());
    terrain.obstacles.push_back(test::prism(c.x(), c.y(), 2.0, z + 1.2, z + 2.5));
  }
  const RayCaster caster(terrain);
  const Lidar lidar;
  LidarScan scan;
  std::vector<float> free_under;
  int judged = 0;
  for (const auto& w : {Eigen::Vector3d(0.37, 0.51, 0.3), Eigen::Vector3d(-6.03, 4.02, 2.0)}) {
    lidar.scan(caster, poseAt(terrain, w.x(), w.y(), w.z(), 3.0), scan, nullptr, 12.0);
    freeSpaceUnderReturns(lidar, scan, 0.05, free_under);
    ASSERT_EQ(free_under.size(), scan.points.size());
    for (size_t i = 0; i < scan.points.size(); ++i) {
      if (!std::isfinite(free_under[i])) continue;
      ++judged;
      const Eigen::Vector3f& p = scan.points[i];
      EXPECT_GE(free_under[i], groundHeight(terrain, p.x(), p.y()) - 0.05)
          << "return " << i << " at (" << p.x() << ", " << p.y() << ")";
    }
  }
  std::printf("returns with free space under them on the hills: %d\n", judged);
  EXPECT_GT(judged, 100);
}

// A canopy from 1.2 m up, 3 to 8 m away: the rays that hit its rim have lower rays under them
// that reach the ground beyond, so the free space under the rim's returns lies near the ground.
// A trunk standing on the ground has no such ray: under its returns lies the trunk.
TEST(Lidar, FreeSpaceUnderACanopysRimReachesTheGround) {
  Terrain terrain = test::flatTerrain(30.0);
  terrain.obstacles.push_back(test::prism(5.5, 0.0, 2.5, 1.2, 3.0));
  terrain.obstacles.push_back(test::prism(-4.0, 0.0, 0.3, 0.0, 3.0));
  const RayCaster caster(terrain);
  const Lidar lidar;
  LidarScan scan;
  lidar.scan(caster, Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.02, 0.45)), scan, nullptr, 12);
  std::vector<float> free_under;
  freeSpaceUnderReturns(lidar, scan, 0.05, free_under);
  int rim = 0, rim_free = 0, trunk = 0, trunk_free = 0;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3f& p = scan.points[i];
    if (p.x() > 2.0 && p.z() > 1.1) {
      ++rim;
      rim_free += free_under[i] < 0.3f ? 1 : 0;
    } else if (p.x() < -3.0 && p.z() > 0.9) {
      ++trunk;
      trunk_free += free_under[i] < 0.3f ? 1 : 0;
    }
  }
  std::printf("canopy rim: %d of %d returns over free space; trunk: %d of %d\n", rim_free, rim,
              trunk_free, trunk);
  ASSERT_GT(rim, 100);
  ASSERT_GT(trunk, 20);
  EXPECT_GT(rim_free, 0.9 * rim);
  EXPECT_EQ(trunk_free, 0);
}

}  // namespace
}  // namespace hapsim::engine
