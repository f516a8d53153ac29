// ElevationMap: flat ground and its footprint, a 15 deg ramp, a tree, a hill's far side, move()
// keeping values exactly, the fusion rule, fast segment sampling, and a seeded hash.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_shape.h"
#include "tests/engine/sensing_test_util.h"

namespace hapsim::engine {
namespace {

constexpr double kMount = 0.45;  // sensor height above the ground (m)

// one noise-free VLP-16 scan from `sensor` fused into a default map centred under it
ElevationMap scanInto(const Terrain& terrain, const Eigen::Isometry3d& sensor) {
  const RayCaster caster(terrain);
  LidarScan scan;
  Lidar().scan(caster, sensor, scan);
  ElevationMap map({}, sensor.translation().head<2>());
  map.integrate(scan.points);
  return map;
}

TEST(ElevationMap, FlatGroundIsFlatAndMatchesTheFootprint) {
  const Terrain terrain = test::flatTerrain(30.0);
  const Eigen::Vector3d o(0.013, 0.027, kMount);
  const ElevationMap map = scanInto(terrain, Eigen::Isometry3d(Eigen::Translation3d(o)));
  ASSERT_EQ(map.cols(), 120);
  ASSERT_EQ(map.rows(), 120);

  // where a level VLP-16 meets the plane z = 0: rings of radius h / tan(-e), 1800 points each
  std::set<std::pair<int, int>> expected;
  for (int b = 0; b < 16; ++b) {
    const double e = degToRad(-15.0 + 2.0 * b);
    if (e >= 0) continue;
    const double r = kMount / std::tan(-e);
    for (int a = 0; a < 1800; ++a) {
      const double phi = 2.0 * M_PI * a / 1800;
      const Eigen::Vector2d p = o.head<2>() + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      const Eigen::Vector2i c = map.cellOf(p);
      if (c.x() >= 0 && c.y() >= 0 && c.x() < map.cols() && c.y() < map.rows())
        expected.insert({c.x(), c.y()});
    }
  }
  int known = 0, both = 0;
  const double blind = kMount / std::tan(degToRad(15.0));  // ~1.68 m
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      if (!map.known(ix, iy)) continue;
      ++known;
      both += expected.count({ix, iy});
      EXPECT_LT(std::abs(map.height(ix, iy)), 0.01) << ix << "," << iy;
      EXPECT_GT((map.cellCenter(ix, iy) - o.head<2>()).norm(), blind - 0.1);
    }
  ASSERT_GT(known, 1000);
  // same cells: intersection over union, allowing a few cell-border roundings
  const double iou = static_cast<double>(both) / (known + expected.size() - both);
  EXPECT_GT(iou, 0.99) << "known " << known << ", expected " << expected.size();
  EXPECT_EQ(map.knownCells(), known);
}

TEST(ElevationMap, RampSlopeFitsWithinHalfADegree) {
  const Terrain terrain = test::rampTerrain(15.0, 12.0);
  const double x = 5.03, y = 0.02;
  // the sensor on a vehicle standing on the incline, pitched nose-up with it
  const Eigen::Isometry3d base = Eigen::Translation3d(x, y, groundHeight(terrain, x, y)) *
                                 Eigen::AngleAxisd(degToRad(-15.0), Eigen::Vector3d::UnitY()) *
                                 Eigen::Isometry3d::Identity();
  const Lidar lidar;
  const ElevationMap map = scanInto(terrain, lidar.sensorPose(base));
  // least squares z = c0 + c1 x + c2 y over known cells well inside the incline (0 < x < 10)
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> zs;
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      const Eigen::Vector2d c = map.cellCenter(ix, iy);
      if (!map.known(ix, iy) || c.x() < 0.5 || c.x() > 9.5 || std::abs(c.y()) > 5.5) continue;
      rows.emplace_back(1.0, c.x(), c.y());
      zs.push_back(map.height(ix, iy));
    }
  ASSERT_GT(rows.size(), 500u);
  Eigen::MatrixXd a(rows.size(), 3);
  Eigen::VectorXd z(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) a.row(i) = rows[i].transpose(), z(i) = zs[i];
  const Eigen::Vector3d coef = a.colPivHouseholderQr().solve(z);
  const double slope_deg = radToDeg(std::atan(std::hypot(coef(1), coef(2))));
  EXPECT_NEAR(slope_deg, 15.0, 0.5);
  EXPECT_NEAR(coef(2), 0.0, 0.01);  // no cross slope
}

TEST(ElevationMap, TreeShowsAsTallCells) {
  Terrain terrain = test::flatTerrain(30.0);
  const Eigen::Vector2d tree(3.0, 0.5);
  terrain.obstacles.push_back(test::prism(tree.x(), tree.y(), 0.2, -0.1, 3.0));
  const ElevationMap map =
      scanInto(terrain, Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, kMount)));
  double tallest = 0;
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      if (!map.known(ix, iy)) continue;
      const double d = (map.cellCenter(ix, iy) - tree).norm();
      if (d < 0.35) tallest = std::max(tallest, static_cast<double>(map.height(ix, iy)));
      if (d > 0.5) {
        EXPECT_LT(std::abs(map.height(ix, iy)), 0.01) << "phantom at " << ix << "," << iy;
      }
    }
  // the +15 deg beam meets the trunk's near face at 0.45 + 2.8 tan 15 = 1.2 m, but the map keeps
  // no return above the overhang band: the trunk reads 0.8 m, still a wall to every edge
  EXPECT_NEAR(tallest, ElevationMapDef{}.overhang_clearance, 0.05);
}

// A canopy from 1.2 m up over flat ground: the 0.5 m tall robot drives under it, and with the
// overhang band the map says so; without it (as a 2.5-D map keeping the highest return per cell
// does) the canopy's underside reads as a wall 1.2 m high. Scans from five poses of an approach,
// judged within 4.5 m of the last: farther out, cells between the VLP-16's last rings (5.1 and
// 8.6 m on level ground) see only the underside and no ground near them until the robot is
// closer.
TEST(ElevationMap, CanopyAboveTheBandIsNotAWall) {
  Terrain terrain = test::flatTerrain(30.0);
  const Eigen::Vector2d canopy(4.0, 0.0);
  terrain.obstacles.push_back(test::prism(canopy.x(), canopy.y(), 2.5, 1.2, 3.0));
  const RayCaster caster(terrain);
  // the share of the known cells under the canopy that read as more than 0.5 m above the ground
  auto wallShare = [&](const ElevationMapDef& def) {
    ElevationMap map(def, Eigen::Vector2d(0.0, 0.0));
    LidarScan scan;
    for (double x : {-2.0, -1.5, -1.0, -0.5, 0.0}) {
      Lidar().scan(caster, Eigen::Isometry3d(Eigen::Translation3d(x, 0.02, kMount)), scan);
      map.integrate(scan.points);
    }
    int known = 0, wall = 0;
    for (int iy = 0; iy < map.rows(); ++iy)
      for (int ix = 0; ix < map.cols(); ++ix)
        if (map.known(ix, iy) && (map.cellCenter(ix, iy) - canopy).norm() < 2.3 &&
            map.cellCenter(ix, iy).norm() < 4.5) {
          ++known;
          wall += map.height(ix, iy) > 0.5 ? 1 : 0;
        }
    EXPECT_GT(known, 50);
    return static_cast<double>(wall) / known;
  };
  ElevationMapDef off;
  off.overhang_clearance = std::numeric_limits<double>::infinity();
  const double with_band = wallShare(ElevationMapDef{}), without = wallShare(off);
  std::printf("canopy wall share: %.3f with the band, %.3f without\n", with_band, without);
  EXPECT_LT(with_band, 0.1);
  EXPECT_GT(without, 0.5);
}

// The same canopy seen from farther out, where its rim falls between the VLP-16's rings and no
// ground return lies near it: the band alone keeps the rim as a wall (the lowest return near
// it is the rim), while the rays that passed under the rim to the ground beyond bound the local
// ground, and the rim is dropped. Every known cell under the canopy is judged.
TEST(ElevationMap, CanopyRimBetweenTheRingsIsNotAWall) {
  Terrain terrain = test::flatTerrain(30.0);
  const Eigen::Vector2d canopy(4.0, 0.0);
  terrain.obstacles.push_back(test::prism(canopy.x(), canopy.y(), 2.5, 1.2, 3.0));
  const RayCaster caster(terrain);
  const Lidar lidar;
  auto wallShare = [&](bool rays) {
    ElevationMap map(ElevationMapDef{}, Eigen::Vector2d(-2.0, 0.0));
    LidarScan scan;
    std::vector<float> free_under;
    int known = 0, wall = 0;
    for (double x : {-3.5, -3.0, -2.5, -2.0}) {
      lidar.scan(caster, Eigen::Isometry3d(Eigen::Translation3d(x, 0.02, kMount)), scan);
      freeSpaceUnderReturns(lidar, scan, 0.5 * map.resolution(), free_under);
      map.integrate(scan.points,
                    rays ? std::span<const float>(free_under) : std::span<const float>());
      for (int iy = 0; iy < map.rows(); ++iy)
        for (int ix = 0; ix < map.cols(); ++ix)
          if (map.known(ix, iy) && (map.cellCenter(ix, iy) - canopy).norm() < 2.5) {
            ++known;
            wall += map.height(ix, iy) > 0.5 ? 1 : 0;
          }
    }
    EXPECT_GT(known, 200);
    return static_cast<double>(wall) / known;
  };
  const double with_rays = wallShare(true), band_only = wallShare(false);
  std::printf("canopy wall share after each scan: %.4f with the rays, %.4f with the band only\n",
              with_rays, band_only);
  EXPECT_LT(with_rays, 0.005);
  EXPECT_GT(band_only, 0.02);
}

// A cell first seen with only an overhang's returns (nothing lower around yet) holds the
// overhang; a later scan that sees the ground beside it puts the cell above the band, and the
// cell is forgotten (its own returns are all overhang) or takes the scan's lower height.
TEST(ElevationMap, OverhangSeenFromAfarIsForgotten) {
  ElevationMap map({}, Eigen::Vector2d::Zero());
  const Eigen::Vector2i c = map.cellOf({0.05, 0.05});
  const Eigen::Vector2i d = map.cellOf({0.25, 0.05});
  map.integrate(std::vector<Eigen::Vector3f>{{0.05f, 0.05f, 1.5f}, {0.25f, 0.05f, 1.5f}});
  EXPECT_FLOAT_EQ(map.height(c.x(), c.y()), 1.5f);
  map.integrate(std::vector<Eigen::Vector3f>{
      {0.05f, 0.05f, 1.5f}, {0.15f, 0.05f, 0.0f}, {0.25f, 0.05f, 1.5f}, {0.25f, 0.05f, 0.02f}});
  EXPECT_FALSE(map.known(c.x(), c.y()));
  EXPECT_FLOAT_EQ(map.height(d.x(), d.y()), 0.02f);
  EXPECT_FLOAT_EQ(map.height(c.x() + 1, c.y()), 0.0f);
}

TEST(ElevationMap, ForestTreesShowAsTallCells) {
  const Terrain terrain = loadTerrain(test::assetFile("terrain/forest.glb"));
  const Eigen::Vector2d at(0.37, 0.51);
  const ElevationMap map =
      scanInto(terrain, Eigen::Isometry3d(Eigen::Translation3d(
                            at.x(), at.y(), groundHeight(terrain, at.x(), at.y()) + kMount)));
  int tall = 0;
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      if (!map.known(ix, iy)) continue;
      const Eigen::Vector2d c = map.cellCenter(ix, iy);
      if (map.height(ix, iy) < groundHeight(terrain, c.x(), c.y()) + 0.5) continue;
      ++tall;
      // every tall cell lies on an obstacle
      bool near = false;
      for (const Obstacle& ob : terrain.obstacles) {
        Eigen::AlignedBox2d box;
        for (const auto& v : ob.mesh.vertices) box.extend((ob.pose * v.cast<double>()).head<2>());
        near = near || box.exteriorDistance(c) < map.resolution();
      }
      EXPECT_TRUE(near) << "tall cell off every obstacle at " << c.transpose();
    }
  EXPECT_GT(tall, 5);
}

TEST(ElevationMap, FarSideOfAHillStaysUnknown) {
  // a 1.2 m ridge across the world at x = 4: rays that clear its crest climb away for good
  const Terrain terrain = test::gridTerrain(
      30.0, 0.1, [](double x, double) { return 1.2 * std::exp(-std::pow((x - 4.0) / 0.6, 2)); });
  const ElevationMap map =
      scanInto(terrain, Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, kMount)));
  int front = 0, behind = 0;
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      const Eigen::Vector2d c = map.cellCenter(ix, iy);
      if (std::abs(c.y()) > 2.0) continue;
      if (c.x() > 3.0 && c.x() < 3.9) front += map.known(ix, iy);
      if (c.x() > 4.3) behind += map.known(ix, iy);
    }
  EXPECT_GT(front, 50);  // the near face is seen...
  EXPECT_EQ(behind, 0);  // ...and nothing behind the crest
}

TEST(ElevationMap, MoveKeepsOverlapExactlyAndForgetsTheRest) {
  const Terrain terrain = loadTerrain(test::assetFile("terrain/hills.ply"));
  const Eigen::Vector2d start(0.3, -0.4);
  ElevationMap map = scanInto(
      terrain, Eigen::Isometry3d(Eigen::Translation3d(
                   start.x(), start.y(), groundHeight(terrain, start.x(), start.y()) + kMount)));
  ASSERT_GT(map.knownCells(), 1000);
  // world cell -> (height, count) before the move
  auto snapshot = [](const ElevationMap& m) {
    std::map<std::pair<int, int>, std::pair<float, int>> s;
    const Eigen::Vector2i o = (m.origin() / m.resolution()).array().round().cast<int>();
    for (int iy = 0; iy < m.rows(); ++iy)
      for (int ix = 0; ix < m.cols(); ++ix)
        s[{o.x() + ix, o.y() + iy}] = {m.height(ix, iy), m.count(ix, iy)};
    return s;
  };
  const Eigen::Vector2d shifts[] = {{1.37, -0.84}, {-2.51, 0.66}, {0.04, 3.3}};
  for (const Eigen::Vector2d& shift : shifts) {
    const auto before = snapshot(map);
    const Eigen::Vector2i old_origin =
        (map.origin() / map.resolution()).array().round().cast<int>();
    map.move(map.cellCenter(map.cols() / 2, map.rows() / 2) + shift);
    const Eigen::Vector2i origin = (map.origin() / map.resolution()).array().round().cast<int>();
    ASSERT_NE(origin, old_origin);
    int kept = 0;
    for (int iy = 0; iy < map.rows(); ++iy)
      for (int ix = 0; ix < map.cols(); ++ix) {
        const auto it = before.find({origin.x() + ix, origin.y() + iy});
        const float h = map.height(ix, iy);
        if (it == before.end()) {
          EXPECT_TRUE(std::isnan(h));
          EXPECT_EQ(map.count(ix, iy), 0);
        } else {
          // bit for bit, unknown included
          EXPECT_EQ(std::memcmp(&h, &it->second.first, sizeof h), 0) << ix << "," << iy;
          EXPECT_EQ(map.count(ix, iy), it->second.second);
          kept += map.known(ix, iy);
        }
      }
    EXPECT_GT(kept, 100);
  }
  // a move of a whole window forgets everything, and coming back does not bring it back
  const Eigen::Vector2d here = map.cellCenter(map.cols() / 2, map.rows() / 2);
  map.move(here + Eigen::Vector2d(20.0, 0.0));
  EXPECT_EQ(map.knownCells(), 0);
  map.move(here);
  EXPECT_EQ(map.knownCells(), 0);
}

TEST(ElevationMap, FusionRule) {
  ElevationMap map({}, Eigen::Vector2d::Zero());
  const Eigen::Vector2i c = map.cellOf({0.05, 0.05});
  auto scan = [&](std::vector<float> zs) {
    std::vector<Eigen::Vector3f> pts;
    for (float z : zs) pts.emplace_back(0.05f, 0.05f, z);
    map.integrate(pts);
  };
  scan({1.00f, 0.97f});  // a scan's cell height is its highest point
  EXPECT_FLOAT_EQ(map.height(c.x(), c.y()), 1.00f);
  scan({1.04f});  // within the gate: running mean
  EXPECT_FLOAT_EQ(map.height(c.x(), c.y()), 1.02f);
  EXPECT_EQ(map.count(c.x(), c.y()), 2);
  scan({1.60f});  // far above: the taller surface wins at once
  EXPECT_FLOAT_EQ(map.height(c.x(), c.y()), 1.60f);
  EXPECT_EQ(map.count(c.x(), c.y()), 1);
  scan({1.00f});  // far below: ignored, the obstacle stays
  EXPECT_FLOAT_EQ(map.height(c.x(), c.y()), 1.60f);
  // the neighbours stay unknown
  EXPECT_FALSE(map.known(c.x() + 1, c.y()));
}

TEST(ElevationMap, SampleSegmentMatchesTheDefault) {
  // a dense map with scattered holes: one point per cell, every 11th cell left unknown
  ElevationMap map({}, {0.3, 0.2});
  std::vector<Eigen::Vector3f> pts;
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      if ((7 * ix + 3 * iy) % 11 == 0) continue;
      const Eigen::Vector2d c = map.cellCenter(ix, iy);
      pts.emplace_back(c.x(), c.y(), std::sin(c.x()) + 0.3 * std::cos(2.0 * c.y()));
    }
  map.integrate(pts);
  constexpr int kN = 64;
  double fast[kN + 1], slow[kN + 1];
  int known = 0;
  for (int k = 0; k < 50; ++k) {
    const double a = 0.37 * k;
    const Eigen::Vector2d p(2.5 * std::cos(a), 2.5 * std::sin(a)),
        q(-5.9 * std::sin(a), 5.9 * std::cos(a));
    map.sampleSegment(p, q, kN, fast);
    map.MapView::sampleSegment(p, q, kN, slow);  // the interface's reference implementation
    for (int i = 0; i <= kN; ++i) {
      EXPECT_EQ(std::isnan(fast[i]), std::isnan(slow[i]));
      if (!std::isnan(slow[i])) {
        EXPECT_EQ(fast[i], slow[i]);
        ++known;
      }
    }
  }
  EXPECT_GT(known, 1000);
}

TEST(ElevationMap, SameSeedSameHash) {
  const Terrain terrain = loadTerrain(test::assetFile("terrain/hills.ply"));
  const RayCaster caster(terrain);
  LidarDef def;
  def.range_noise_sigma = 0.02;
  def.dropout = 0.05;
  const Lidar lidar(def);
  auto run = [&](uint64_t seed) {
    Rng rng(seed);
    ElevationMap map({}, Eigen::Vector2d::Zero(),
                     Eigen::AlignedBox2d(Eigen::Vector2d(-16, -16), Eigen::Vector2d(16, 16)));
    LidarScan scan;
    for (int i = 0; i < 5; ++i) {
      const double x = 0.7 * i, y = 0.2 * i;
      const Eigen::Isometry3d pose(
          Eigen::Translation3d(x, y, groundHeight(terrain, x, y) + kMount));
      lidar.scan(caster, pose, scan, &rng, 8.5);
      map.move({x, y});
      map.integrate(scan.points);
    }
    EXPECT_GT(map.exploredFraction(), 0.01);
    return map.hash();
  };
  const uint64_t a = run(42), b = run(42), c = run(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(ElevationMap, BadDefinitionNamesTheField) {
  ElevationMapDef d;
  d.resolution = 0;
  try {
    validate(d, "scenario.map");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.map.resolution = 0"), std::string::npos)
        << e.what();
  }
  d = ElevationMapDef{};
  d.max_count = 0;
  EXPECT_THROW(ElevationMap(d, Eigen::Vector2d::Zero()), InputError);
  d = ElevationMapDef{};
  d.overhang_window = 11;
  EXPECT_THROW(ElevationMap(d, Eigen::Vector2d::Zero()), InputError);
  d = ElevationMapDef{};
  d.overhang_clearance = 0;
  EXPECT_THROW(ElevationMap(d, Eigen::Vector2d::Zero()), InputError);
}

}  // namespace
}  // namespace hapsim::engine
