#pragma once
// Lidar: a spinning multi-beam LiDAR mounted on the vehicle (docs/sensing.md).
//
// A scan is instantaneous: every ray leaves the sensor origin at the pose the sensor has at scan
// time (no motion skew within the 0.1 s sweep). Ray r = b * azimuth_steps + a is beam b (elevation
// vertical_deg[b] or evenly spaced from vertical_min_deg to vertical_max_deg, bottom beam first)
// at azimuth step a (angle 2 pi a / azimuth_steps, counter-clockwise from the sensor's +x):
// beam-major, so neighbouring rays are nearly parallel and trace well as packets.
// Rays hit what the RayCaster holds: ground and obstacles, never the vehicle.

#include <btBulletCollisionCommon.h>

#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <vector>

#include "core/rng.h"
#include "engine/ray_caster.h"

namespace hapsim::engine {

/// Everything that defines a LiDAR, SI units. The default is a Velodyne VLP-16.
struct LidarDef {
  int beams = 16;                    // vertical channels
  double vertical_min_deg = -15.0;   // lowest beam elevation (deg, up positive)
  double vertical_max_deg = 15.0;    // highest beam elevation (deg)
  std::vector<double> vertical_deg;  // explicit beam elevations (deg); overrides min/max if set
  int azimuth_steps = 1800;          // rays per beam per revolution (0.2 deg)
  double rate_hz = 10.0;             // revolutions per second (one scan each)
  double range_min = 0.3;            // returns closer than this are dropped (m)
  double range_max = 100.0;          // rays end here (m)
  // sensor pose in the vehicle's base frame (chassis-fixed axes, origin on the ground under the
  // wheel centre): on top of the Scout-like chassis by default
  Eigen::Isometry3d mount = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.45));
  double range_noise_sigma = 0.0;  // Gaussian range noise, standard deviation (m); 0 = none
  double dropout = 0.0;            // probability that a return is lost (0..1)
};

/// A Velodyne VLP-16: 16 beams -15..+15 deg, 1800 azimuth steps, 10 Hz, 0.3-100 m.
LidarDef vlp16();
/// An Ouster OS0/OS1-32-like sensor (the paper's robot): 32 beams over +-22.5 deg, 1024 or 2048
/// azimuth steps, 10 Hz, 0.3-120 m.
LidarDef os32(int azimuth_steps = 1024);
/// Throws InputError naming `where` (e.g. "lidar") and the first invalid field.
void validate(const LidarDef& def, const std::string& where);

/// One scan. Per-ray arrays are indexed by ray (see the file comment).
struct LidarScan {
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  // world frame
  std::vector<float> range;             // per ray: distance (m), NaN when there is no return
  std::vector<int16_t> target;          // per ray: kNoTarget, kGroundTarget or obstacle + 1
  std::vector<Eigen::Vector3f> points;  // world-frame points of the returns, in ray order
  std::vector<uint8_t> open;            // per ray: 1 when it met nothing within `reach`
  float reach = 0;                      // how far the rays were cast (m)
  int returns() const { return static_cast<int>(points.size()); }
};

/// A sensor and its scratch buffers: scan() reuses them, so use one Lidar per thread.
class Lidar {
 public:
  explicit Lidar(const LidarDef& def = {});

  const LidarDef& def() const { return def_; }
  int rays() const { return static_cast<int>(dirs_.size()); }
  /// Unit direction of ray r in the sensor frame.
  const Eigen::Vector3f& direction(int r) const { return dirs_[r]; }
  /// Elevation of beam b (deg).
  double beamElevationDeg(int b) const { return elevation_deg_[b]; }

  /// Sensor pose in the world for a vehicle base pose (base_pose * mount).
  Eigen::Isometry3d sensorPose(const Eigen::Isometry3d& base_pose) const {
    return base_pose * def_.mount;
  }

  /// Scans from the sensor at `sensor_pose` (world). Rays end at min(range_max, max_range), so a
  /// closed loop can cast only as far as its map holds. Noise and dropout, when the def asks for
  /// them, draw from `rng` (which must then be non-null): for each return, in ray order, one
  /// uniform for dropout (if dropout > 0), then one Gaussian for noise (if sigma > 0). Both the
  /// ground and the obstacle pass use caster.threads() threads; the answers do not depend on it.
  void scan(const RayCaster& caster, const Eigen::Isometry3d& sensor_pose, LidarScan& out,
            Rng* rng = nullptr, double max_range = std::numeric_limits<double>::infinity()) const;

  /// The same rays cast one by one through btCollisionWorld::rayTest: the slow reference the
  /// tests and `hapsim bench lidar` compare against. No noise or dropout; objects for which
  /// `skip` returns true (e.g. the vehicle's own bodies) are ignored. `target` is kGroundTarget
  /// for every hit (Bullet does not know our obstacle ids).
  void scanBullet(const btCollisionWorld& world, const Eigen::Isometry3d& sensor_pose,
                  LidarScan& out, const std::function<bool(const btCollisionObject*)>& skip = {},
                  double max_range = std::numeric_limits<double>::infinity()) const;

 private:
  void finish(LidarScan& out, Rng* rng) const;
  // the obstacle pass after the ground pass, split over caster.threads() (see lidar.cpp)
  void castObstacles(const RayCaster& caster, const Eigen::Isometry3d& sensor_pose,
                     float reach) const;
  void castObstacle(const RayCaster& caster, int index, const Eigen::Isometry3d& sensor_pose,
                    float reach, std::vector<RayHit>& hits, std::vector<int>& candidates) const;

  LidarDef def_;
  std::vector<Eigen::Vector3f> dirs_;  // sensor frame, unit
  std::vector<double> elevation_deg_;
  std::vector<double> tan_elevation_;  // tan of each beam's elevation (the obstacle cull)
  mutable std::vector<Eigen::Vector3f> world_dirs_;  // scratch, one per ray
  mutable std::vector<RayHit> hits_;                 // scratch
  mutable std::vector<int> candidates_;              // scratch: rays that may meet one obstacle
};

/// Free space under each return: out[i] is the lowest height (world z, m) at which another ray of
/// the same scan, one that ended farther out, passed over the horizontal position of return i
/// (points[i]) within `lateral_tolerance` (m); +inf where none did. The ground there lies below
/// that height, so a return far above it hangs over free space (a canopy's rim seen from afar,
/// whose ground no return has shown yet). Rays are compared within one azimuth step (the rays a
/// spinning sensor fires together), each against the beams below it. A ray that met nothing
/// passed freely up to `reach`; a lost one (dropout, too close) says nothing.
void freeSpaceUnderReturns(const Lidar& lidar, const LidarScan& scan, double lateral_tolerance,
                           std::vector<float>& out);

/// How two scans of the same rays compare.
struct ScanAgreement {
  int rays = 0;
  int agree = 0;               // both miss, or both hit within the tolerance
  int only_a = 0, only_b = 0;  // rays only one of them returned
  double max_abs_diff = 0;     // largest |range_a - range_b| over rays both returned (m)
  double fraction() const { return rays ? static_cast<double>(agree) / rays : 1.0; }
};

/// Compares two scans ray by ray; `tolerance` in m.
ScanAgreement compareScans(const LidarScan& a, const LidarScan& b, double tolerance);

/// A standard normal variate from `rng` (Box-Muller on two uniforms; our own, so a seed gives
/// the same numbers with every standard library).
double gaussian(Rng& rng);

}  // namespace hapsim::engine
