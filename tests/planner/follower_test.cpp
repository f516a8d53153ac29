// Pure pursuit follower: limits, slowing for slope, curvature and the path end, turning in place.
#include "planner/follower.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planner/params.h"
#include "tests/planner/test_maps.h"

namespace hapsim::planner {
namespace {

std::vector<Eigen::Vector3d> straight(double length) {
  return {{0.0, 0.0, 0.0}, {length, 0.0, 0.0}};
}

// drives a unicycle along `path` for `seconds`, returns the speeds seen
std::vector<double> drive(Follower& f, const std::vector<Eigen::Vector3d>& path, Pose2& pose,
                          double seconds, const MapView* map = nullptr, double dt = 0.02) {
  std::vector<double> speeds;
  double v = 0.0;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    const Command c = f.command(path, pose, v, dt, map);
    EXPECT_LE(c.v - v, f.params().max_accel * dt + 1e-9);
    EXPECT_LE(v - c.v, f.params().max_decel * dt + 1e-9);
    EXPECT_LE(std::fabs(c.omega), f.params().max_yaw_rate + 1e-12);
    v = c.v;
    pose.yaw += c.omega * dt;
    pose.xy += v * dt * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
    speeds.push_back(v);
  }
  return speeds;
}

TEST(Follower, AcceleratesWithinLimitsAndStopsAtTheEnd) {
  Follower f(FollowerParams{});
  Pose2 pose;
  const std::vector<double> v = drive(f, straight(10.0), pose, 20.0);
  double vmax = 0.0;
  for (double s : v) vmax = std::max(vmax, s);
  EXPECT_NEAR(vmax, f.params().max_speed, 1e-9);
  EXPECT_NEAR(pose.xy.x(), 10.0, 0.15);
  EXPECT_NEAR(pose.xy.y(), 0.0, 1e-6);
  EXPECT_EQ(v.back(), 0.0);
}

TEST(Follower, SlowsOnASlope) {
  const double s = std::tan(degToRad(15.0));
  test::FunctionMap ramp(200, 100, 0.1, {-1.0, -5.0},
                         [s](const Eigen::Vector2d& p) { return s * p.x(); });
  const GridMap flat = test::flatGrid(200, 100, 0.1, {-1.0, -5.0});
  Follower a(FollowerParams{}), b(FollowerParams{});
  Pose2 pa, pb;
  const std::vector<double> on_ramp = drive(a, straight(15.0), pa, 6.0, &ramp);
  const std::vector<double> on_flat = drive(b, straight(15.0), pb, 6.0, &flat);
  EXPECT_NEAR(on_flat.back(), 1.0, 1e-9);
  // 15° of a 20° full-slow slope: 1 - 0.6 * 0.736 = 0.56 of cruise
  EXPECT_LT(on_ramp.back(), 0.7);
  EXPECT_GT(on_ramp.back(), 0.4);
}

TEST(Follower, SlowsInCurvesAndTurnsInPlaceForAPathBehind) {
  Follower f(FollowerParams{});
  // a circle of radius 1 m: v <= sqrt(a_lat r) = 0.77 (and <= yaw_rate r = 1)
  std::vector<Eigen::Vector3d> circle;
  for (int i = 0; i <= 80; ++i) {
    const double t = i * 2.0 * kPi / 80.0;
    circle.push_back({std::sin(t), 1.0 - std::cos(t), 0.0});
  }
  Pose2 pose;
  const std::vector<double> v = drive(f, circle, pose, 5.0);
  double vmax = 0.0;
  for (double s : v) vmax = std::max(vmax, s);
  EXPECT_LT(vmax, 0.85);
  EXPECT_GT(vmax, 0.5);
  Follower g(FollowerParams{});
  Pose2 facing_away{{0.0, 0.0}, kPi};
  const Command c = g.command(straight(5.0), facing_away, 0.0, 0.02);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_GT(std::fabs(c.omega), 0.0);
  Follower h(FollowerParams{});
  Pose2 start;
  double vh = 0.0;
  for (int i = 0; i < 10; ++i) vh = h.command(straight(10.0), start, 0.0, 0.1).v;
  EXPECT_NEAR(vh, 0.5, 1e-9);                                // 10 x 0.1 s at 0.5 m/s²
  EXPECT_NEAR(h.command({}, start, 0.5, 0.1).v, 0.4, 1e-9);  // empty path: brake at max_decel
}

// The planner's path starts at the robot and may go back to a tree root just behind it before
// the branch ahead (the root changes only once the robot is root_change_distance from it). The
// look-ahead point is where the path leaves the look-ahead circle, so the robot drives on along
// the branch; a point the look-ahead distance along the folded path would lie beside the robot,
// behind its axle, and the robot would turn on the spot, back and forth, without getting ahead.
TEST(Follower, APathFoldingBackToARootBehindTheRobotIsDrivenForwards) {
  Follower f(FollowerParams{});
  const Eigen::Vector3d root(-0.3, 0.1, 0.0), ahead(1.5, 0.1, 0.0), far(3.0, 0.1, 0.0);
  Pose2 pose;
  double v = 0.0;
  int turns_on_the_spot = 0;
  for (int i = 0; i < 150; ++i) {  // 3 s, the path rebuilt from the robot every tick
    std::vector<Eigen::Vector3d> path{{pose.xy.x(), pose.xy.y(), 0.0}, root, ahead, far};
    // as the planner re-roots its tree once the robot is root_change_distance from the root
    if ((pose.xy - root.head<2>()).norm() > HapParams{}.root_change_distance)
      path.erase(path.begin() + 1);
    const Command c = f.command(path, pose, v, 0.02);
    if (c.v == 0.0 && c.omega != 0.0) ++turns_on_the_spot;
    v = c.v;
    pose.yaw += c.omega * 0.02;
    pose.xy += v * 0.02 * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
  }
  EXPECT_EQ(turns_on_the_spot, 0);
  EXPECT_GT(pose.xy.x(), 1.0);
  EXPECT_LT(std::fabs(wrapAngle(pose.yaw)), 0.5);
}

// A band of unknown ground across the path (a ditch's floor in the LiDAR's shadow, which a far
// scan had bridged when the path's edges were checked): the robot stops with its front wheels
// short of it. Without the rule it drives on through the band to the path's end.
TEST(Follower, StopsWithItsFrontWheelsShortOfUnseenGroundOnThePath) {
  const test::FunctionMap band(
      200, 100, 0.1, {-1.0, -5.0}, [](const Eigen::Vector2d&) { return 0.0; },
      [](const Eigen::Vector2d& p) { return p.x() < 3.0 || p.x() > 3.5; });
  TipGeometry tip;
  tip.com_height = 0.25;
  tip.front_lever = tip.rear_lever = 0.25;
  tip.lateral_lever = 0.35;
  for (const bool on : {true, false}) {
    FollowerParams params;
    params.stop_before_unseen = on;
    Follower f(params);
    f.setTipGeometry(tip);
    Pose2 pose;
    const std::vector<double> v = drive(f, straight(10.0), pose, 15.0, &band);
    if (on) {
      EXPECT_LT(pose.xy.x() + tip.front_lever, 3.0);
      EXPECT_GT(pose.xy.x() + tip.front_lever, 2.8);  // stopped close to it, not far back
      EXPECT_EQ(v.back(), 0.0);
    } else {
      EXPECT_GT(pose.xy.x(), 9.0);
    }
  }
}

// a path across a channel shorter than the body: the body would touch its far side, and the
// follower holds its speed to stop before the first station where it would (the planner grew the
// path's edges when the channel was not seen as it is now)
TEST(Follower, StopsBeforeWhereItsBodyWouldTouchTheGround) {
  const test::FunctionMap channel(200, 100, 0.1, {-1.0, -5.0}, [](const Eigen::Vector2d& p) {
    const double u = std::fabs(p.x() - 4.0);
    return u >= 0.4 ? 0.0 : -0.25 * (1.0 - u / 0.4);
  });
  HapParams edge;
  edge.slope_max = slopeFromDeg(35.0);
  edge.slope_sum_max = std::numeric_limits<double>::infinity();
  edge.body_length = 0.93;
  const std::vector<Eigen::Vector3d> path = straight(10.0);
  const double stop = Follower::bodyContactAhead(channel, path, 0.0, 8.0, edge);
  EXPECT_GT(stop, 3.0);  // the front wheels reach the floor at x ≈ 3.75
  EXPECT_LT(stop, 3.8);
  // standing where the body already touches, nothing is held: it must be able to drive out
  // (the first station that fails lies one cell past `stop`)
  EXPECT_TRUE(std::isinf(Follower::bodyContactAhead(channel, path, stop + 0.1, 1.0, edge)));
  for (const bool on : {true, false}) {
    FollowerParams params;
    params.stop_before_body_contact = on;
    Follower f(params);
    f.setEdgeCheck(edge);
    Pose2 pose;
    const std::vector<double> v = drive(f, path, pose, 15.0, &channel);
    if (on) {
      EXPECT_LT(pose.xy.x(), stop + 0.05);
      EXPECT_GT(pose.xy.x(), stop - 0.3);
      EXPECT_EQ(v.back(), 0.0);
    } else {
      EXPECT_GT(pose.xy.x(), 9.0);
    }
  }
}

// the limits run from the follower's own command: a vehicle that trails its command (uphill,
// measured speed 0) still gets a growing command, up to cruise
TEST(Follower, CommandGrowsWhileTheMeasuredSpeedLags) {
  Follower f(FollowerParams{});
  Pose2 pose;
  double v = 0.0;
  for (int i = 0; i < 150; ++i) {
    const double before = v;
    v = f.command(straight(20.0), pose, 0.0, 0.02).v;
    EXPECT_LE(v - before, f.params().max_accel * 0.02 + 1e-12);
  }
  EXPECT_NEAR(v, f.params().max_speed, 1e-9);
}

// an in-place turn goes on until the heading error is half the threshold, so a heading error
// just at the threshold does not alternate between turning on the spot and a slow arc
TEST(Follower, InPlaceTurnHasHysteresis) {
  Follower f(FollowerParams{});
  const double a = f.params().rotate_in_place_angle;
  Pose2 pose{{0.0, 0.0}, -(a + 0.05)};  // path straight ahead along +x, heading error a + 0.05
  EXPECT_EQ(f.command(straight(10.0), pose, 0.0, 0.02).v, 0.0);
  pose.yaw = -(a - 0.05);  // inside the threshold: still turning on the spot
  EXPECT_EQ(f.command(straight(10.0), pose, 0.0, 0.02).v, 0.0);
  pose.yaw = -0.4 * a;  // below half of it: driving again
  EXPECT_GT(f.command(straight(10.0), pose, 0.0, 0.02).v, 0.0);
  Follower g(FollowerParams{});
  pose.yaw = -(a - 0.05);  // a fresh follower at the same heading drives an arc
  EXPECT_GT(g.command(straight(10.0), pose, 0.0, 0.02).v, 0.0);
}

// At a rim whose far side is unseen (unknown cells 0.3 m ahead of the robot's centre), the path
// turning back: the turn's 0.6 m disc is not known, so the follower first backs straight up, then
// turns on the spot where the disc is known. With the check off it turns where it stands, its
// body sweeping over the unknown.
TEST(Follower, BacksUpBeforeTurningWhereTheTurnDiscIsUnknown) {
  GridMap map = test::flatGrid(100, 40, 0.1, {-5.0, -2.0});
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 53; ix < map.cols(); ++ix) map.set(ix, iy, GridMap::kUnknown);  // x >= 0.3
  const std::vector<Eigen::Vector3d> back = {{0.0, 0.0, 0.0}, {-4.0, 0.0, 0.0}};
  Follower f(FollowerParams{});
  Pose2 pose;  // at the origin, facing +x: the rim is 0.3 m ahead
  drive(f, back, pose, 4.0, &map);
  EXPECT_LT(pose.xy.x(), -0.25);  // backed up before turning ...
  EXPECT_GT(std::cos(pose.yaw), -1.0 + 1e-9);
  EXPECT_LT(std::cos(pose.yaw), 0.0);  // ... and then turned towards the path
  FollowerParams off;
  off.turn_check_radius = 0.0;
  Follower g(off);
  Pose2 stay;
  drive(g, back, stay, 1.0, &map);
  EXPECT_NEAR(stay.xy.x(), 0.0, 1e-9);  // turned on the spot, at the rim
  EXPECT_GT(std::fabs(stay.yaw), 0.3);
}

// At a start between an unknown rim ahead and a 1 m drop 0.8 m behind, a back-up over known
// ground alone reverses off the drop; with the planner's edge check the line back is infeasible,
// so the robot turns where it stands.
// a left turn whose inside is a 2 m pit 0.4 m from both legs: every path edge's strip passes the
// edge check, but pure pursuit's arc cuts the corner over the pit (the hazard suite's pits world:
// the Scout fell in at a pit's corner). With the sweep check on the arc hugs the corner.
TEST(Follower, TheArcsSweepPassesTheEdgeCheckAtACornerBesideAPit) {
  GridMap map = test::flatGrid(100, 100, 0.1, {-5.0, -5.0});
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix)
      if (-5.0 + (ix + 0.5) * 0.1 < -0.4 && -5.0 + (iy + 0.5) * 0.1 > 0.4) map.set(ix, iy, -2.0f);
  const std::vector<Eigen::Vector3d> corner = {{-3.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 3.0, 0.0}};
  // how close the body's centre comes to the pit (its half width is 0.35 m)
  auto closest = [&](Follower& f) {
    Pose2 pose;
    pose.xy = {-3.0, 0.0};
    double v = 0.0, nearest = 1e9;
    for (int i = 0; i < 600; ++i) {
      const Command c = f.command(corner, pose, v, 0.02, &map);
      v = c.v;
      pose.yaw += c.omega * 0.02;
      pose.xy += v * 0.02 * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
      const Eigen::Vector2d out(std::max(0.0, pose.xy.x() + 0.4), std::max(0.0, 0.4 - pose.xy.y()));
      nearest = std::min(nearest, out.norm());
    }
    EXPECT_GT(pose.xy.y(), 2.0);  // around the corner
    return nearest;
  };
  HapParams scout;  // the strip as the runner sets it for the Scout
  scout.footprint_half_width = 0.35;
  FollowerParams on;
  on.sweep_check = true;
  Follower checked(on);
  checked.setEdgeCheck(scout);
  FollowerParams off;  // the default (the sweep check off), and pure pursuit's own corner cut
  off.max_corner_cut = 0.0;
  Follower unchecked(off);
  unchecked.setEdgeCheck(scout);
  EXPECT_LT(closest(unchecked), 0.3);  // a wheel over the rim
  EXPECT_GT(closest(checked), 0.35);
}

// Pure pursuit drives the chord to its look-ahead point, and at a right-angle corner that chord
// cuts 0.3-0.4 m inside the path, past the strip its legs were checked on (0.15 m beyond the
// body's half width). With max_corner_cut the look-ahead point comes back along the path until the
// chord keeps within 0.15 m of it (hazard suite: the rolling pit's corner, the ring wall's).
TEST(Follower, TheBodyCutsACornerByNoMoreThanMaxCornerCut) {
  const std::vector<Eigen::Vector3d> corner = {{-3.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 3.0, 0.0}};
  auto deepestCut = [&](double max_cut) {
    FollowerParams p;
    p.max_corner_cut = max_cut;
    Follower f(p);
    Pose2 pose;
    pose.xy = {-3.0, 0.0};
    double v = 0.0, deepest = 0.0;
    for (int i = 0; i < 600; ++i) {
      const Command c = f.command(corner, pose, v, 0.02);
      v = c.v;
      pose.yaw += c.omega * 0.02;
      pose.xy += v * 0.02 * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
      if (pose.xy.x() < 0.0 && pose.xy.y() > 0.0)  // inside the corner: the distance to the path
        deepest = std::max(deepest, std::min(-pose.xy.x(), pose.xy.y()));
    }
    EXPECT_GT(pose.xy.y(), 2.5);  // around the corner
    return deepest;
  };
  EXPECT_GT(deepestCut(0.0), 0.25);
  EXPECT_LT(deepestCut(0.15), 0.17);  // the unicycle's own lag past the chord: 2 cm
}

TEST(Follower, BacksUpOnlyAlongAFeasibleLine) {
  GridMap map = test::flatGrid(100, 40, 0.1, {-5.0, -2.0});
  for (int iy = 0; iy < map.rows(); ++iy) {
    for (int ix = 53; ix < map.cols(); ++ix) map.set(ix, iy, GridMap::kUnknown);  // x >= 0.3
    for (int ix = 0; ix < 42; ++ix) map.set(ix, iy, -1.0f);                       // x < -0.8
  }
  const std::vector<Eigen::Vector3d> back = {{0.0, 0.0, 0.0}, {-4.0, 0.0, 0.0}};
  Follower known_only(FollowerParams{});
  Pose2 a;
  drive(known_only, back, a, 1.5, &map);
  EXPECT_LT(a.xy.x(), -0.1);  // backing towards the drop, still facing +x
  EXPECT_NEAR(a.yaw, 0.0, 1e-9);
  Follower checked(FollowerParams{});
  checked.setEdgeCheck(HapParams{});
  Pose2 b;
  drive(checked, back, b, 1.5, &map);
  EXPECT_NEAR(b.xy.x(), 0.0, 1e-9);  // turning where it stands
  EXPECT_GT(std::fabs(b.yaw), 0.5);
}

}  // namespace
}  // namespace hapsim::planner

namespace hapsim::planner {
namespace {

// the Scout's tip geometry: a 0.498 m wheelbase, outer treads 0.35 m out, CoM 0.25 m up
TipGeometry scout() {
  TipGeometry g;
  g.com_height = 0.25;
  g.front_lever = g.rear_lever = 0.249;
  g.lateral_lever = 0.3495;
  return g;
}

Eigen::Vector3d upPitchedNoseDown(double deg) {
  const double a = deg * kPi / 180.0;
  return {-std::sin(a), 0.0, std::cos(a)};  // the world's up leans back in a nose-down frame
}

TEST(Follower, EnergySpeedIsTheSpeedWhoseEnergyTipsTheVehicle) {
  const TipGeometry g = scout();
  // level: the pitch edges are the nearer ones, reach 0.3528 m at 44.9 deg from the vertical
  const double reach = std::hypot(0.249, 0.25), phi = std::atan2(0.249, 0.25);
  const double level = std::sqrt(2 * 9.81 * reach * (1 - std::cos(phi)));
  EXPECT_NEAR(Follower::energySpeed(g, Eigen::Vector3d::UnitZ()), level, 1e-12);
  EXPECT_NEAR(level, 1.42, 0.01);
  // nose down 20 deg: the front edge is 20 deg nearer, gravity fully across it
  const double down20 = std::sqrt(2 * 9.81 * reach * (1 - std::cos(phi - 20 * kPi / 180)));
  EXPECT_NEAR(Follower::energySpeed(g, upPitchedNoseDown(20)), down20, 1e-12);
  EXPECT_NEAR(down20, 0.80, 0.01);
  // nose up 20 deg is the same for the rear edge; past the pitch-over angle nothing is left
  EXPECT_NEAR(Follower::energySpeed(g, upPitchedNoseDown(-20)), down20, 1e-12);
  EXPECT_EQ(Follower::energySpeed(g, upPitchedNoseDown(50)), 0.0);
  // rolled 30 deg: the downhill tread's edge (54.4 - 30 deg from the vertical) is the nearest,
  // 0.87 m/s
  const double a = 30 * kPi / 180;
  const double rolled = Follower::energySpeed(g, {0.0, std::sin(a), std::cos(a)});
  EXPECT_LT(rolled, level);
  EXPECT_GT(rolled, down20);
}

TEST(Follower, EnergySpeedRatioHoldsTheSpeedNoseDown) {
  FollowerParams p, no_limit;
  p.energy_speed_ratio = 0.5;
  no_limit.energy_speed_ratio = 0.0;
  Follower on(p), off(no_limit), blind(p);
  on.setTipGeometry(scout());
  off.setTipGeometry(scout());
  const Eigen::Vector3d up = upPitchedNoseDown(20);
  double v_on = 0, v_off = 0, v_blind = 0;
  Pose2 pose;
  for (int i = 0; i < 300; ++i) {
    v_on = on.command(straight(50.0), pose, v_on, 0.02, nullptr, &up).v;
    v_off = off.command(straight(50.0), pose, v_off, 0.02, nullptr, &up).v;
    v_blind = blind.command(straight(50.0), pose, v_blind, 0.02, nullptr, &up).v;  // no geometry
  }
  EXPECT_NEAR(v_on, 0.5 * Follower::energySpeed(scout(), up), 1e-9);
  EXPECT_NEAR(v_off, 1.0, 1e-9);
  EXPECT_NEAR(v_blind, 1.0, 1e-9);
}

}  // namespace
}  // namespace hapsim::planner
