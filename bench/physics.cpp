// bench physics: Bullet steps per second and real-time factor of the vehicle on a terrain,
// side by side: heightfield vs BVH mesh ground, GJK vs analytic wheel contact
// (engine/wheel_contact.h) and the vehicle variants.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "bench/bench.h"
#include "bench/bullet_zones.h"
#include "bench/shared/sensing.h"
#include "core/outcome.h"
#include "core/stats.h"
#include "engine/terrain_io.h"
#include "engine/vehicle_sim.h"

namespace hapsim::bench {

namespace {

struct Case {
  const char* name;
  bool mesh;
  engine::Axle axle;
  engine::WheelShape wheels;
  engine::WheelContact contact;
};

struct CaseResult {
  long steps = 0;
  double steps_per_s = 0;
  std::string outcome;
  double contacts_us = 0, solver_us = 0;  // thread CPU per step in Bullet's zones
};

// the drive: a slow weave from the terrain centre, the same in every case
engine::DriveCommand weave(double t) { return {0.8, 0.4 * std::sin(0.3 * t)}; }

CaseResult runCase(const engine::Terrain& terrain, const Case& c, double sim_s) {
  engine::VehicleDef v = engine::defaultScout2();
  v.axle = c.axle;
  v.wheel_shape = c.wheels;
  engine::TerrainCollisionOptions col;
  col.force_mesh = c.mesh;
  const Eigen::Vector2d centre = groundExtent(terrain).center();
  engine::WorldDef world;
  world.wheel_contact = c.contact;
  engine::VehicleSim sim(terrain, v, {centre.x(), centre.y(), 0.0}, world, col);
  const long n = std::lround(sim_s / sim.world().dt());
  BulletZoneTimer zones;
  const auto t0 = std::chrono::steady_clock::now();
  long steps = 0;
  for (; steps < n && !sim.monitor().outcome(); ++steps) {
    sim.vehicle().setCommand(weave(sim.time()));
    sim.step();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const BulletZoneTimes z = zones.times();
  const double per = steps > 0 ? 1e6 / static_cast<double>(steps) : 0.0;
  const std::optional<Outcome> outcome = sim.monitor().outcome();
  return {steps, steps / wall, outcome ? toString(*outcome) : "none", z.contacts_s * per,
          z.solver_s * per};
}

}  // namespace

Result benchPhysics(const PhysicsOptions& o) {
  const std::string& path = o.terrain;
  const engine::Terrain terrain = engine::loadTerrain(path);
  using engine::Axle;
  using engine::WheelContact;
  using engine::WheelShape;
  // the first two are the default vehicle with today's (GJK) and the analytic wheel contact
  const Case cases[] = {
      {"heightfield_rigid_cylinder_gjk", false, Axle::kRigid, WheelShape::kCylinder,
       WheelContact::kGjk},
      {"heightfield_rigid_cylinder_analytic", false, Axle::kRigid, WheelShape::kCylinder,
       WheelContact::kAnalytic},
      {"mesh_rigid_cylinder_gjk", true, Axle::kRigid, WheelShape::kCylinder, WheelContact::kGjk},
      {"mesh_rigid_cylinder_analytic", true, Axle::kRigid, WheelShape::kCylinder,
       WheelContact::kAnalytic},
      {"heightfield_suspended_cylinder_gjk", false, Axle::kSuspended, WheelShape::kCylinder,
       WheelContact::kGjk},
      {"heightfield_suspended_cylinder_analytic", false, Axle::kSuspended, WheelShape::kCylinder,
       WheelContact::kAnalytic},
      {"heightfield_rigid_sphere", false, Axle::kRigid, WheelShape::kSphere, WheelContact::kGjk},
  };
  const double dt = engine::WorldDef{}.dt;
  nlohmann::json results = nlohmann::json::array();
  double gjk_sps = 0, analytic_sps = 0, mesh_sps = 0;
  for (const Case& c : cases) {
    if (!o.only.empty() && std::string(c.name).find(o.only) == std::string::npos) continue;
    std::vector<double> sps;
    CaseResult r;
    for (int i = 0; i < o.repeats; ++i) {
      r = runCase(terrain, c, o.sim_s);
      sps.push_back(r.steps_per_s);
    }
    const double median = quantileAtIndex(std::move(sps), 0.5);
    if (&c == &cases[0]) gjk_sps = median;
    if (&c == &cases[1]) analytic_sps = median;
    if (&c == &cases[3]) mesh_sps = median;
    results.push_back(
        {{"name", c.name},
         {"ground", c.mesh ? "bvh_mesh" : "heightfield"},
         {"axle", c.axle == engine::Axle::kRigid ? "rigid" : "suspended"},
         {"wheels", c.wheels == engine::WheelShape::kCylinder ? "cylinder" : "sphere"},
         {"wheel_contact", engine::toString(c.contact)},
         {"steps", r.steps},
         {"steps_per_s", median},
         {"contacts_us_per_step", r.contacts_us},
         {"solver_us_per_step", r.solver_us},
         {"rtf", median * dt},
         {"outcome", r.outcome}});
    if (!o.quiet)
      std::fprintf(stderr,
                   "%-40s %9.0f steps/s  RTF %6.1f  contacts %5.1f us, solver %5.1f us per step  "
                   "(%ld steps, %s)\n",
                   c.name, median, median * dt, r.contacts_us, r.solver_us, r.steps,
                   r.outcome.c_str());
  }
  const nlohmann::json j = {
      {"bench", "physics"},
      {"terrain", path},
      {"triangles", terrain.ground.triangles.size()},
      {"dt", dt},
      {"sim_s", o.sim_s},
      {"repeats", o.repeats},
      {"cases", results},
      {"default_wheel_contact", engine::toString(engine::WorldDef{}.wheel_contact)},
      {"rtf_gjk", gjk_sps * dt},
      {"rtf_analytic", analytic_sps * dt},
      {"analytic_over_gjk", gjk_sps > 0 ? analytic_sps / gjk_sps : 0.0},
      {"target_analytic_over_gjk", 3.0},
      {"heightfield_over_mesh", mesh_sps > 0 ? analytic_sps / mesh_sps : 0.0},
      {"target_rtf", 40.0}};
  return {j, ""};
}

}  // namespace hapsim::bench
