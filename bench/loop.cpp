// bench loop: the closed loop's real-time factor next to physics alone, in one run.
// The physics-only pass drives the same vehicle on the same terrain for the same sim time with
// the commands the loop's vehicle actually followed (replayed at 10 Hz), so the two differ only by
// sensing, mapping, planning and following.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "bench/bench.h"
#include "bench/bullet_zones.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::bench {

namespace {

constexpr double kTargetRatio = 0.66;

// one closed-loop run and its physics-only replay with the wheel contact `contact`
nlohmann::json measure(const std::string& path, engine::WheelContact contact, bool quiet) {
  scenarios::Scenario sc = scenarios::loadScenario(path);
  engine::WorldDef world;
  world.wheel_contact = contact;
  // per-phase thread CPU time: the runner's phases, and Bullet's contact and solver zones inside
  // the physics step (both on the main thread)
  scenarios::LoopProfile prof;
  scenarios::RunObserver observer;
  observer.profile = &prof;
  BulletZoneTimer zones;
  const scenarios::RunRecord rec = scenarios::runScenario(sc, observer, {}, world);
  const BulletZoneTimes loop_zones = zones.times();
  zones.reset();
  const double loop_sim = rec.result["sim_time_s"].get<double>();
  const double loop_wall = rec.result["wall_time_s"].get<double>();

  // physics alone: replay the loop's measured (v, omega) samples as commands. Open loop the
  // replay drifts off the driven path; it stops at the first monitor outcome, because a vehicle
  // that has left the terrain (or lies tipped) steps far faster than one driving on it
  engine::VehicleSim sim(sc.terrain, sc.spec.vehicle, sc.spec.start, world,
                         engine::TerrainCollisionOptions{}, sc.spec.limits.monitor);
  const auto& traj = rec.trajectory;
  const auto t0 = std::chrono::steady_clock::now();
  size_t k = 0;
  while (sim.time() < loop_sim && !sim.monitor().outcome()) {
    while (k + 1 < traj.size() && traj[k + 1].t <= sim.time()) ++k;
    if (!traj.empty()) sim.vehicle().setCommand({traj[k].v, traj[k].omega});
    sim.step();
  }
  const double phys_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rtf_loop = loop_sim / loop_wall, rtf_physics = sim.time() / phys_wall;
  const BulletZoneTimes phys_zones = zones.times();
  const double oracle_s = rec.result["oracle_wall_time_s"].get<double>();
  const double main_accounted = prof.physics_s + prof.follower_s + prof.logging_s;
  const double worker = prof.lidar_s + prof.map_s + prof.planner_s;
  auto perStepUs = [&](double s) { return prof.steps > 0 ? s / prof.steps * 1e6 : 0.0; };
  const nlohmann::json phases = {
      {"physics_s", prof.physics_s},
      {"physics_contacts_s", loop_zones.contacts_s},
      {"physics_solver_s", loop_zones.solver_s},
      {"physics_other_s", prof.physics_s - loop_zones.contacts_s - loop_zones.solver_s},
      {"follower_s", prof.follower_s},
      {"logging_s", prof.logging_s},
      {"main_other_s", prof.main_cpu_s - main_accounted},
      {"main_cpu_s", prof.main_cpu_s},
      {"lidar_s", prof.lidar_s},
      {"map_s", prof.map_s},
      {"planner_s", prof.planner_s},
      {"worker_cpu_s", worker},
      {"main_wait_for_worker_wall_s", prof.wait_s},
      {"steps", prof.steps},
      {"ticks", prof.ticks},
      {"physics_us_per_step", perStepUs(prof.physics_s)},
      {"contacts_us_per_step", perStepUs(loop_zones.contacts_s)},
      {"planner_ms_per_tick", prof.ticks > 0 ? prof.planner_s / prof.ticks * 1e3 : 0.0},
  };
  if (!quiet) {
    std::fprintf(stderr,
                 "%s: rtf_loop %.1f, rtf_physics %.1f; thread CPU (s): physics %.2f (contacts "
                 "%.2f, solver %.2f)  follower %.3f"
                 "  logging %.3f  | worker: lidar %.2f  map %.2f  planner %.2f\n",
                 engine::toString(contact), rtf_loop, rtf_physics, prof.physics_s,
                 loop_zones.contacts_s, loop_zones.solver_s, prof.follower_s, prof.logging_s,
                 prof.lidar_s, prof.map_s, prof.planner_s);
  }
  const std::optional<Outcome> physics_outcome = sim.monitor().outcome();
  return {{"wheel_contact", engine::toString(contact)},
          {"scenario", sc.spec.name},
          {"outcome", toString(rec.outcome)},
          {"sim_time_s", loop_sim},
          {"loop_wall_s", loop_wall},
          {"physics_wall_s", phys_wall},
          {"physics_sim_s", sim.time()},
          {"physics_outcome", physics_outcome ? toString(*physics_outcome) : "none"},
          {"rtf_loop", rtf_loop},
          {"rtf_physics", rtf_physics},
          // the loop's pace with a core per thread: sim time over the busier thread's CPU time
          // (what wall time reads on an idle 2-core machine, whatever else runs now)
          {"rtf_loop_cpu",
           loop_sim / std::max(prof.main_cpu_s, prof.lidar_s + prof.map_s + prof.planner_s)},
          {"oracle_wall_s", oracle_s},
          {"phases_cpu", phases},
          {"physics_pass_contacts_s", phys_zones.contacts_s},
          {"physics_pass_solver_s", phys_zones.solver_s},
          {"ratio", rtf_loop / rtf_physics},
          {"target_ratio", kTargetRatio},
          {"planner_tick_ms_p50", rec.result["planner_tick_ms_p50"]},
          {"planner_tick_ms_p99", rec.result["planner_tick_ms_p99"]},
          {"planner_cpu_ms_p99", rec.result["planner_cpu_ms_p99"]},
          {"trajectory_hash", rec.result["trajectory_hash"]}};
}

}  // namespace

Result benchLoop(const LoopOptions& o) {
  const std::string& path = o.scenario;
  std::vector<engine::WheelContact> contacts;
  if (o.wheel_contact != "analytic") contacts.push_back(engine::WheelContact::kGjk);
  if (o.wheel_contact != "gjk") contacts.push_back(engine::WheelContact::kAnalytic);
  nlohmann::json runs = nlohmann::json::array();
  for (engine::WheelContact c : contacts) runs.push_back(measure(path, c, o.quiet));
  // the top-level fields are the first run's (today's GJK contact unless only analytic ran)
  nlohmann::json j = runs.front();
  j["bench"] = "loop";
  j["runs"] = runs;
  if (runs.size() == 2) {
    j["rtf_loop_analytic_over_gjk"] =
        runs[1]["rtf_loop"].get<double>() / runs[0]["rtf_loop"].get<double>();
    j["rtf_loop_cpu_analytic_over_gjk"] =
        runs[1]["rtf_loop_cpu"].get<double>() / runs[0]["rtf_loop_cpu"].get<double>();
    j["target_rtf_loop_analytic_over_gjk"] = 2.5;
  }
  return {j, ""};
}

}  // namespace hapsim::bench
