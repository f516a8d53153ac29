#pragma once
// Monitor: reads the vehicle's attitude, wheel loads and contacts after every physics step and
// turns them into outcome events (tipped, stuck, fell_off, physics_error).
//
// Tip-over rule (any one, held continuously for its hold time):
//   1. roll or pitch beyond its limit (|roll| > roll_limit_deg, |pitch| > pitch_limit_deg), or
//   2. wheel lift past a tip axis: both wheels of one side (or one end) carry no load while
//      |roll| (or |pitch|) exceeds lift_min_tilt_deg — a rigid vehicle balanced on two wheels at
//      that tilt is past its static tip angle or about to be, or
//   3. the chassis rests on a side or the roof: a contact that supports it (normal within 45 deg of
//      world up) on a face whose normal is more than 60 deg from the chassis up axis. Belly
//      contacts (high-centred) and bumper hits against walls are not tips.
// Stuck: over the last stuck_window_s the commanded speed averaged above stuck_min_command but the
// vehicle never got stuck_distance_m away from where it was at the window's start (the farthest
// point counts, so a turn on the spot and a drive back past the start is not stuck). Fell off: the
// CoM left the terrain's xy bounds or fell more than fall_margin_m below its lowest point. Physics
// error: NaN state or runaway velocity.

#include <array>
#include <deque>
#include <optional>
#include <string>

#include "core/outcome.h"
#include "engine/vehicle.h"

namespace hapsim::engine {

struct MonitorDef {
  double roll_limit_deg = 60;            // rule 1
  double pitch_limit_deg = 60;           // rule 1
  double tilt_hold_s = 0.3;              // rule 1 hold time
  double lift_min_tilt_deg = 30;         // rule 2: tilt needed before a two-wheel lift counts
  double lift_hold_s = 0.5;              // rule 2 hold time
  double chassis_hold_s = 0.2;           // rule 3 hold time
  double contact_load_fraction = 0.002;  // a wheel is in contact above this fraction of m g
  double stuck_window_s = 10;            // stuck: look-back window
  double stuck_distance_m = 0.15;        // stuck: moved less than this over the window
  double stuck_min_command = 0.05;       // stuck: while commanding more than this speed (m/s)
  double fall_margin_m = 2.0;            // fell off: below terrain min z by this much
  double max_linear_speed = 30;          // physics error above this (m/s)
  double max_angular_speed = 60;         // physics error above this (rad/s)
};

/// What the monitor read after one step.
struct VehicleSample {
  double t = 0;                         // sim time (s)
  Eigen::Vector3d position{0, 0, 0};    // base frame origin (m)
  double roll = 0, pitch = 0, yaw = 0;  // ZYX Euler angles of the chassis (rad)
  double v = 0;                         // forward speed (m/s)
  double omega = 0;                     // yaw rate about world z (rad/s)
  std::array<double, 4> wheel_load{};   // normal force per wheel (N)
  std::array<bool, 4> wheel_contact{};
  double ltr = 0;                // (F_right - F_left) / (F_right + F_left); 0 when airborne
  bool chassis_contact = false;  // chassis touches the ground or an obstacle
  bool chassis_upset = false;    // ... on a side or the roof (rule 3)
};

class Monitor {
 public:
  explicit Monitor(const MonitorDef& def = {}) : def_(def) {}

  /// Reads the state after a World::step(); returns it. Updates the outcome once.
  const VehicleSample& update(const World& world, const Vehicle& vehicle);

  const VehicleSample& last() const { return last_; }
  /// The first outcome detected: tipped, stuck, fell_off or physics_error (core/outcome.h);
  /// none while the run is fine.
  std::optional<Outcome> outcome() const { return outcome_; }
  /// Human-readable reason for the outcome ("roll 63.1 deg > 60 for 0.30 s", …).
  const std::string& reason() const { return reason_; }
  double outcomeTime() const { return outcome_time_; }

  double maxAbsRoll() const { return max_roll_; }    // (rad)
  double maxAbsPitch() const { return max_pitch_; }  // (rad)
  double maxAbsLtr() const { return max_ltr_; }

  /// Limits used for "fell off" (world z of the lowest ground, xy bounds); unset = no check.
  void setBounds(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { bounds_ = {lo, hi}; }

 private:
  void decide(const Vehicle& vehicle);
  void setOutcome(Outcome o, std::string reason);

  MonitorDef def_;
  VehicleSample last_;
  std::optional<Outcome> outcome_;
  std::string reason_;
  double outcome_time_ = 0;
  double max_roll_ = 0, max_pitch_ = 0, max_ltr_ = 0;
  double tilt_since_ = -1, lift_since_ = -1, upset_since_ = -1;  // start of a held condition
  struct Track {
    double t, x, y, cmd;
  };
  std::deque<Track> history_;  // for the stuck rule
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bounds_;
};

}  // namespace hapsim::engine
