#pragma once
// planner::Follower: pure pursuit for a skid-steer robot, with speed, acceleration and turn-rate
// limits, slowing down for curvature, slope (read from the map) and the end of the path.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "planner/geometry.h"
#include "planner/map_view.h"
#include "planner/params.h"

namespace hapsim::planner {

/// Body-frame command: forward speed (m/s) and yaw rate (rad/s, counter-clockwise).
struct Command {
  double v = 0.0;
  double omega = 0.0;
};

class Follower {
 public:
  /// Validates `params` (throws std::invalid_argument).
  explicit Follower(const FollowerParams& params);

  /// Command for this control step. `path`: waypoints from the planner (xy used, z ignored);
  /// `speed_now`: the vehicle's forward speed (m/s), which sets the look-ahead distance; `dt`:
  /// control period (s); `map`: when given, the slope ahead slows the robot. An empty or
  /// one-point path brings the robot to a stop. The acceleration and turn-rate limits work from
  /// the follower's own previous command, never from a measured speed: on a slope the vehicle
  /// trails its command, and limiting against the measurement keeps the command from growing.
  Command command(const std::vector<Eigen::Vector3d>& path, const Pose2& pose, double speed_now,
                  double dt, const MapView* map = nullptr);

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

  /// Slope ratio |Δh|/Δl ahead of `from` toward `to` over `probe` m, 0 if unknown.
  static double slopeAhead(const MapView& map, const Eigen::Vector2d& from,
                           const Eigen::Vector2d& to, double probe);
  /// True when every map sample within `radius` of `c` (one per cell, on rings one cell apart)
  /// is known.
  static bool discKnown(const MapView& map, const Eigen::Vector2d& c, double radius);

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
};

}  // namespace hapsim::planner
