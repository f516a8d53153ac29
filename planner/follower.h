#pragma once
// planner::Follower: pure pursuit for a skid-steer robot, with speed, acceleration and turn-rate
// limits, slowing down for curvature, slope (read from the map) and the end of the path.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/map_view.h"
#include "planner/geometry.h"
#include "planner/operating_area.h"
#include "planner/params.h"

namespace hapsim::planner {

/// Body-frame command: forward speed (m/s) and yaw rate (rad/s, counter-clockwise).
struct Command {
  double v = 0.0;
  double omega = 0.0;
};

/// Where a rigid vehicle tips: its centre of mass above the contact plane and its horizontal
/// distances to the four support edges (the axles' contact lines, the outer treads), in metres;
/// for the energy-stability speed (FollowerParams::energy_speed_ratio).
struct TipGeometry {
  double com_height = 0;
  double front_lever = 0, rear_lever = 0, lateral_lever = 0;
  double gravity = 9.81;  // m/s^2
};

class Follower {
 public:
  /// Validates `params` (throws std::invalid_argument).
  explicit Follower(const FollowerParams& params);

  /// Command for this control step. `path`: waypoints from the planner (xy used, z ignored);
  /// `speed_now`: the vehicle's forward speed (m/s), which sets the look-ahead distance; `dt`:
  /// control period (s); `map`: when given, the slope ahead slows the robot, and unknown ground
  /// on the path ahead holds its speed to a stop short of it (stop_before_unseen). An empty or
  /// one-point path brings the robot to a stop. The acceleration and turn-rate limits work from
  /// the follower's own previous command, never from a measured speed: on a slope the vehicle
  /// trails its command, and limiting against the measurement keeps the command from growing.
  /// `up_body`: the world's up direction in the vehicle's frame (x forward, y left, z up; an
  /// IMU's gravity reading), for the energy-stability speed.
  Command command(const std::vector<Eigen::Vector3d>& path, const Pose2& pose, double speed_now,
                  double dt, const MapView* map = nullptr,
                  const Eigen::Vector3d* up_body = nullptr);

  /// Forgets the last command (speed and turn-rate limiting start from 0) and any in-place turn.
  void reset() {
    last_v_ = 0.0;
    last_omega_ = 0.0;
    rotating_ = false;
    reversed_ = 0.0;
  }
  const FollowerParams& params() const { return p_; }

  /// The feasibility check (α, β, strip; planner/feasibility.h) a back-up must pass: the robot
  /// backs up only along a line the planner would accept as an edge. Without it (the default) a
  /// back-up needs only known ground behind.
  void setEdgeCheck(const HapParams& p) { edge_params_ = p; }
  /// The mission's operating area: command() reads its map fenced to it (FencedMap), so a check
  /// that reaches beyond the area meets a wall, as the planner's do. Default: none.
  void setOperatingArea(const OperatingArea& area) { area_ = area; }
  /// The vehicle's tip geometry, for FollowerParams::energy_speed_ratio.
  void setTipGeometry(const TipGeometry& g) { tip_ = g; }
  /// The speed (m/s) whose kinetic energy, per unit mass, equals the least work that tips a
  /// vehicle of geometry `g` standing with the world's up at `up_body` (its frame) over one of
  /// its support edges: sqrt(2 g_i L (1 - cos phi)), L the centre of mass's distance from the
  /// edge, phi its angle from the vertical through the edge, g_i gravity across the edge. 0 once
  /// the centre of mass is past an edge.
  static double energySpeed(const TipGeometry& g, const Eigen::Vector3d& up_body);

  /// Slope ratio |Δh|/Δl ahead of `from` toward `to` over `probe` m, 0 if unknown.
  static double slopeAhead(const MapView& map, const Eigen::Vector2d& from,
                           const Eigen::Vector2d& to, double probe);
  /// True when every map sample within `radius` of `c` (one per cell, on rings one cell apart)
  /// is known.
  static bool discKnown(const MapView& map, const Eigen::Vector2d& c, double radius);
  /// Arc length from s_from along the path to where unknown ground may begin (the last known
  /// sample, one cell apart, before the first unknown one), within horizon (m); +inf where there
  /// is none.
  static double unseenAhead(const MapView& map, const std::vector<Eigen::Vector3d>& path,
                            double s_from, double horizon);
  /// Arc length from s_from along the path to the last station, one cell apart, before the
  /// first where the body check fails (planner::checkBody with p), within horizon (m); +inf
  /// where there is none, or where it fails at s_from already.
  static double bodyContactAhead(const MapView& map, const std::vector<Eigen::Vector3d>& path,
                                 double s_from, double horizon, const HapParams& p);

 private:
  Command limit(double v_target, double kappa_or_omega, double dt, bool is_curvature = false,
                bool reverse = false);
  // the in-place turn, or backing up first where the turn's disc is not known (see
  // FollowerParams::turn_check_radius)
  Command turnInPlace(double alpha, const Pose2& pose, double dt, const MapView* map);

  // the arc of curvature kappa from the pose, as long as the look-ahead chord, passes the edge
  // check chord by chord (FollowerParams::sweep_check)
  bool arcClear(const MapView& map, const Pose2& pose, double kappa, double chord) const;
  FollowerParams p_;
  double last_v_ = 0.0;  // previous command (m/s, rad/s)
  double last_omega_ = 0.0;
  bool rotating_ = false;                 // in an in-place turn (hysteresis, see command())
  double reversed_ = 0.0;                 // backed up so far before this turn (m)
  std::optional<HapParams> edge_params_;  // see setEdgeCheck
  std::optional<TipGeometry> tip_;        // see setTipGeometry
  std::optional<OperatingArea> area_;     // see setOperatingArea
};

}  // namespace hapsim::planner
