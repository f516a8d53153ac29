#include "bench/bullet_zones.h"

#include <LinearMath/btQuickprof.h>

#include <cstring>

#include "core/thread_cpu.h"

namespace hapsim::bench {

namespace {

enum Phase { kNone, kContacts, kSolver };

// per thread: the zone depth, the measured zone open (if any) and the running totals
struct ZoneState {
  int depth = 0;
  int open_depth = -1;
  Phase open = kNone;
  double t0 = 0;
  BulletZoneTimes totals;
};
thread_local ZoneState tls;

btEnterProfileZoneFunc* previous_enter = nullptr;
btLeaveProfileZoneFunc* previous_leave = nullptr;

double threadCpuS() { return 1e-3 * threadCpuMs(); }

// the zone names of Bullet 3.24's btCollisionWorld and btDiscreteDynamicsWorld
Phase phaseOf(const char* name) {
  if (std::strcmp(name, "performDiscreteCollisionDetection") == 0 ||
      std::strcmp(name, "createPredictiveContacts") == 0 ||
      std::strcmp(name, "CCD motion clamping") == 0)
    return kContacts;
  if (std::strcmp(name, "solveConstraints") == 0) return kSolver;
  return kNone;
}

void enterZone(const char* name) {
  ZoneState& s = tls;
  ++s.depth;
  if (s.open != kNone) return;  // nested in a measured zone
  const Phase p = phaseOf(name);
  if (p == kNone) return;
  s.open = p;
  s.open_depth = s.depth;
  s.t0 = threadCpuS();
}

void leaveZone() {
  ZoneState& s = tls;
  if (s.open != kNone && s.depth == s.open_depth) {
    const double dt = threadCpuS() - s.t0;
    (s.open == kContacts ? s.totals.contacts_s : s.totals.solver_s) += dt;
    s.open = kNone;
    s.open_depth = -1;
  }
  --s.depth;
}

}  // namespace

BulletZoneTimer::BulletZoneTimer() {
  previous_enter = btGetCurrentEnterProfileZoneFunc();
  previous_leave = btGetCurrentLeaveProfileZoneFunc();
  reset();
  btSetCustomEnterProfileZoneFunc(enterZone);
  btSetCustomLeaveProfileZoneFunc(leaveZone);
}

BulletZoneTimer::~BulletZoneTimer() {
  btSetCustomEnterProfileZoneFunc(previous_enter);
  btSetCustomLeaveProfileZoneFunc(previous_leave);
}

BulletZoneTimes BulletZoneTimer::times() const { return tls.totals; }

void BulletZoneTimer::reset() { tls = ZoneState{}; }

}  // namespace hapsim::bench
