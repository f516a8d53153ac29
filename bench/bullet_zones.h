#pragma once
// Thread CPU time spent inside Bullet's own profile zones (its BT_PROFILE markers), read through
// Bullet's custom zone hooks: how much of a physics step is contact generation and how much the
// constraint solver. For benchmarks only; the hooks measure, they never change a step.

namespace hapsim::bench {

/// CPU seconds of the calling thread inside Bullet's zones since the timer started.
struct BulletZoneTimes {
  double contacts_s = 0;  // broadphase, narrowphase, predictive contacts, CCD sweeps
  double solver_s = 0;    // the sequential-impulse constraint solver
};

/// Installs the hooks for its lifetime (one at a time per process); times() reads the calling
/// thread's totals, so read it on the thread that stepped the physics.
class BulletZoneTimer {
 public:
  BulletZoneTimer();
  ~BulletZoneTimer();
  BulletZoneTimer(const BulletZoneTimer&) = delete;
  BulletZoneTimer& operator=(const BulletZoneTimer&) = delete;
  BulletZoneTimes times() const;
  /// Zeroes the calling thread's totals.
  void reset();
};

}  // namespace hapsim::bench
