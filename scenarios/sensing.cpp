#include "scenarios/sensing.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "engine/map_fill.h"
#include "engine/terrain_stats.h"

namespace hapsim::scenarios {

namespace {

// radius around the robot in which the planner's view interpolates the LiDAR's blind zone (m)
constexpr double kBlindZoneRadius = 2.5;
// the longest run of unknown cells the gap fill bridges, whatever the geometry allows (cells)
constexpr int kMaxFillGapCells = 40;
// the planner's view is fenced this far inside the terrain's edge (m): about half the vehicle's
// length, so with the footprint strip the centre line keeps ~1 m from the rim
constexpr double kFenceInset = 0.5;
// the planners read a wall this high above the terrain's highest point beyond the fence (m)
constexpr double kFenceWallHeight = 2.0;

// the elevation map may hold points out to its window's half diagonal: the LiDAR need not cast
// further (docs/sensing.md: rays are clipped to what the map can hold)
double mapRange(const engine::ElevationMapDef& m) { return 0.5 * std::hypot(m.width, m.height); }

// range (m, from the sensor) at which the LiDAR's lowest beam meets level ground
double firstRingRange(const engine::LidarDef& lidar) {
  double lowest = lidar.vertical_min_deg;
  if (!lidar.vertical_deg.empty())
    lowest = *std::min_element(lidar.vertical_deg.begin(), lidar.vertical_deg.end());
  const double down = std::tan(degToRad(-lowest));
  const double z = lidar.mount.translation().z();
  return down > 0.0 && z > 0.0 ? z / down : kBlindZoneRadius;
}

// which gaps may be filled (engine/map_fill.h): none that could hide a step the vehicle's
// clearance cannot take
engine::GapRule gapRule(const engine::LidarDef& lidar, const engine::VehicleDef& vehicle) {
  engine::GapRule rule;
  rule.step_max = vehicle.ground_clearance;
  rule.min_height = std::max(lidar.mount.translation().z(), 1e-3);
  rule.min_range = firstRingRange(lidar);
  rule.max_gap = kMaxFillGapCells;
  return rule;
}

// the part of the map around the robot the planner's view interpolates (engine/map_fill.h): from
// the footprint's circumcircle out to the first known cell within twice the blind radius
engine::BlindZone blindZone(const engine::VehicleDef& vehicle, double resolution) {
  engine::BlindZone zone;
  zone.radius = kBlindZoneRadius;
  zone.own_radius = 0.5 * std::hypot(vehicle.length, vehicle.width) + resolution;
  zone.ring_radius = 2.0 * kBlindZoneRadius;
  return zone;
}

// the plane the footprint stands on: the chassis frame's z = 0 plane, where sense() writes the
// proprioceptive patch
engine::Footing footing(const Eigen::Isometry3d& base) {
  engine::Footing f;
  f.center = base.translation().head<2>();
  f.z = base.translation().z();
  const Eigen::Vector3d n = base.rotation().col(2);
  if (n.z() > 1e-6) f.slope = Eigen::Vector2d(-n.x() / n.z(), -n.y() / n.z());
  return f;
}

}  // namespace

planner::TipGeometry tipGeometry(const engine::VehicleDef& vehicle) {
  const engine::VehicleStatics statics = engine::computeStatics(vehicle);
  planner::TipGeometry g;
  g.com_height = vehicle.com_height;
  g.front_lever = vehicle.wheelbase / 2 - vehicle.com_x;  // statics has the rear one only
  g.rear_lever = statics.rear_lever;
  g.lateral_lever = statics.lateral_lever;
  return g;
}

Eigen::Vector3d upInBody(const Eigen::Isometry3d& pose) {
  return pose.linear().transpose() * Eigen::Vector3d::UnitZ();
}

Fence terrainFence(const engine::Terrain& terrain) {
  const engine::TerrainStats st = engine::terrainStats(terrain);
  return {Eigen::AlignedBox2d(st.min_xy + Eigen::Vector2d::Constant(kFenceInset),
                              st.max_xy - Eigen::Vector2d::Constant(kFenceInset)),
          static_cast<float>(st.z_max + kFenceWallHeight)};
}

planner::OperatingArea operatingArea(const Fence& fence) {
  return {{fence.area.min(), fence.area.max()}, fence.wall_z};
}

Sensing::Sensing(const engine::LidarDef& lidar, const engine::ElevationMapDef& map,
                 const engine::VehicleDef& vehicle, const Eigen::AlignedBox2d& area,
                 const Eigen::Vector2d& center, const Eigen::AlignedBox2d& explored_box)
    : map_def_(map),
      vehicle_(vehicle),
      lidar_(lidar),
      map_(map, center, explored_box),
      area_(area),
      blind_(blindZone(vehicle, map.resolution)),
      blind_history_(blind_.radius),
      gap_rule_(gapRule(lidar, vehicle)),
      lidar_mount_(lidar.mount) {}

void Sensing::sense(const engine::RayCaster& caster, const Eigen::Isometry3d& base, Rng* rng,
                    GridMap& out) {
  scan(caster, base, rng);
  update(base, out);
}

void Sensing::scan(const engine::RayCaster& caster, const Eigen::Isometry3d& base, Rng* rng) {
  lidar_.scan(caster, lidar_.sensorPose(base), scan_, rng, mapRange(map_def_));
}

void Sensing::update(const Eigen::Isometry3d& base, GridMap& out) {
  map_.move(base.translation().head<2>());
  if (map_def_.overhang_rays && std::isfinite(map_def_.overhang_clearance)) {
    engine::freeSpaceUnderReturns(lidar_, scan_, 0.5 * map_def_.resolution, free_under_);
    map_.integrate(scan_.points, free_under_);
  } else {
    map_.integrate(scan_.points);
  }
  // proprioception: the robot stands on the ground under its footprint, which the LiDAR cannot
  // see (its blind zone reaches ~1.7 m out: 0.45 m mount, -15 deg lowest beam)
  patch_.clear();
  const double res = map_def_.resolution, hl = 0.5 * vehicle_.length, hw = 0.5 * vehicle_.width;
  for (double x = -hl; x <= hl + 1e-9; x += res)
    for (double y = -hw; y <= hw + 1e-9; y += res) {
      const Eigen::Vector3d p = base * Eigen::Vector3d(x, y, 0);
      const Eigen::Vector2i c = map_.cellOf(p.head<2>());
      if (!map_.known(c.x(), c.y())) patch_.push_back(p.cast<float>());
    }
  map_.integrate(patch_);
  // the planner's view: ring gaps closed, and the blind zone interpolated from the footprint out
  engine::GapRule gaps = gap_rule_;
  gaps.sensor = (base * lidar_mount_).translation();
  engine::fillGaps(map_, gaps, out);
  const engine::Footing foot = footing(base);
  blind_history_.add(foot.center);
  engine::fillBlindZone(out, foot, blind_, &area_,
                        map_def_.blind_fill_start_only ? &blind_history_ : nullptr);
}

}  // namespace hapsim::scenarios
