// Building a scenario's terrain (file or generator, plus placed obstacles) and checking its poses.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/terrain_shape.h"
#include "engine/terrain_stats.h"
#include "engine/vehicle_sim.h"
#include "scenarios/scenario.h"

namespace hapsim::scenarios {

namespace {

constexpr int kCylinderSides = 16;
// obstacles sit this far into the ground so no gap shows on a slope (m)
constexpr double kObstacleSink = 0.05;
// a start closer than this to an obstacle's footprint box is inside it (m): about half the
// vehicle's width
constexpr double kStartClearance = 0.35;

// a cylinder of radius r from z0 to z1 (vertices on the circle), capped on top, and at the bottom
// when `bottom_cap`: closed, it is a convex solid, so the LiDAR takes its face-plane path
// (engine/convex_solid.h)
engine::TriangleMesh cylinderMesh(double r, double z0, double z1, bool bottom_cap) {
  engine::TriangleMesh m;
  for (int i = 0; i < kCylinderSides; ++i) {
    const double a = 2 * M_PI * i / kCylinderSides;
    const float x = static_cast<float>(r * std::cos(a)), y = static_cast<float>(r * std::sin(a));
    m.vertices.emplace_back(x, y, static_cast<float>(z0));
    m.vertices.emplace_back(x, y, static_cast<float>(z1));
  }
  const auto bottom = static_cast<uint32_t>(m.vertices.size());
  if (bottom_cap) m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(z0));
  const auto top = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(z1));
  for (uint32_t i = 0; i < kCylinderSides; ++i) {
    const uint32_t j = (i + 1) % kCylinderSides;
    const uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({t0, t1, top});
    if (bottom_cap) m.triangles.push_back({b1, b0, bottom});
  }
  return m;
}

engine::TriangleMesh boxMesh(double sx, double sy, double h) {
  engine::TriangleMesh m;
  const float x = static_cast<float>(sx / 2), y = static_cast<float>(sy / 2),
              z = static_cast<float>(h);
  m.vertices = {{-x, -y, 0}, {x, -y, 0}, {x, y, 0}, {-x, y, 0},
                {-x, -y, z}, {x, -y, z}, {x, y, z}, {-x, y, z}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

std::string fmtXY(double x, double y) {
  char s[64];
  std::snprintf(s, sizeof s, "(%g, %g)", x, y);
  return s;
}

// "x a..b, y c..d[, z e..f] m"
std::string fmtBox(const Eigen::AlignedBox3d& b, bool with_z) {
  char s[160];
  if (with_z)
    std::snprintf(s, sizeof s, "x %g..%g, y %g..%g, z %g..%g m", b.min().x(), b.max().x(),
                  b.min().y(), b.max().y(), b.min().z(), b.max().z());
  else
    std::snprintf(s, sizeof s, "x %g..%g, y %g..%g m", b.min().x(), b.max().x(), b.min().y(),
                  b.max().y());
  return s;
}

Eigen::AlignedBox3d worldBox(const engine::TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(pose * v.cast<double>());
  return box;
}

// a mesh kept in world coordinates must meet the terrain: overlap the ground's x, y extent and
// reach above its lowest point (a box wholly outside is a wrong offset or frame, never intended)
void checkWorldPlaced(const Eigen::AlignedBox3d& ground, const Eigen::AlignedBox3d& box,
                      const std::string& where) {
  const bool meets_xy = box.min().x() <= ground.max().x() && box.max().x() >= ground.min().x() &&
                        box.min().y() <= ground.max().y() && box.max().y() >= ground.min().y();
  if (!meets_xy)
    throw InputError(where + ": placement = \"world\" puts the mesh at " + fmtBox(box, true) +
                     ", entirely off the terrain (" + fmtBox(ground, false) +
                     "); expected a box that overlaps it (check offset, or the mesh's own frame)");
  if (box.max().z() < ground.min().z()) {
    char z[32];
    std::snprintf(z, sizeof z, "%g", ground.min().z());
    throw InputError(where + ": placement = \"world\" puts the mesh at " + fmtBox(box, true) +
                     ", entirely below the terrain's lowest ground point (z " + z +
                     " m); expected a mesh that reaches the ground (check offset.z)");
  }
}

// the explored mask spans the terrain at the map's resolution (runner.cpp's exploredBox): a wide
// terrain at a fine map would need more memory than the machine has, so it is refused here,
// before anything runs
void checkExploredSize(const ScenarioSpec& spec, const Eigen::AlignedBox3d& ground) {
  const Eigen::AlignedBox2d box(ground.min().head<2>(), ground.max().head<2>());
  const double cells = engine::exploredCells(box, spec.map.resolution);
  if (cells <= engine::kMaxExploredCells) return;
  char msg[320];
  std::snprintf(
      msg, sizeof msg,
      ": scenario.map.resolution = %g: the explored mask over the terrain's %g x %g m "
      "would have %.3g cells; expected at most %.0f (a coarser map.resolution or a smaller "
      "terrain)",
      spec.map.resolution, box.sizes().x(), box.sizes().y(), cells, engine::kMaxExploredCells);
  throw InputError(spec.file + msg);
}

}  // namespace

engine::Terrain buildTerrain(const ScenarioSpec& spec) {
  engine::Terrain t;
  try {
    t = spec.terrain.generate ? engine::generateTerrain(*spec.terrain.generate)
                              : engine::loadTerrain(spec.terrain.file, spec.terrain.load);
  } catch (const InputError& e) {
    throw InputError(spec.file + ": terrain: " + e.what());
  }
  t.friction = spec.terrain.friction;
  Eigen::AlignedBox3d ground_box;
  for (const auto& v : t.ground.vertices) ground_box.extend(v.cast<double>());
  checkExploredSize(spec, ground_box);
  int n = 0;
  for (const ObstacleSpec& o : spec.terrain.obstacles) {
    ++n;
    const std::string name = "obstacle_" + std::to_string(n);
    const std::string where = spec.file + ": terrain.obstacles[" + std::to_string(n) + "]";
    auto loadMesh = [&]() {
      engine::TerrainLoadOptions load;
      load.scale = o.scale;
      try {
        return engine::loadTerrain(o.file, load).ground;
      } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
      }
    };
    if (o.placement == Placement::kWorld) {
      // the file's own coordinates (scaled), turned about the world z axis, then offset; the
      // terrain's scale and offset do not apply (it is placed in hapsim's world, as Gazebo's
      // model pose places a link)
      engine::Obstacle ob;
      ob.name = name;
      ob.mesh = loadMesh();
      ob.pose = Eigen::Translation3d(o.offset) * Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ());
      checkWorldPlaced(ground_box, worldBox(ob.mesh, ob.pose), where);
      t.obstacles.push_back(std::move(ob));
      continue;
    }
    const double z = engine::groundHeight(t, o.x, o.y);
    if (std::isnan(z))
      throw InputError(where + " at " + fmtXY(o.x, o.y) + ": expected a position on the terrain");
    const Eigen::Isometry3d pose = Eigen::Translation3d(o.x, o.y, z - kObstacleSink) *
                                   Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ());
    auto add = [&](const std::string& ob_name, engine::TriangleMesh mesh) {
      engine::Obstacle ob;
      ob.name = ob_name;
      ob.mesh = std::move(mesh);
      ob.pose = pose;
      t.obstacles.push_back(std::move(ob));
    };
    if (o.kind == "cylinder") {
      add(name, cylinderMesh(o.radius, 0, o.height, false));
    } else if (o.kind == "box") {
      add(name, boxMesh(o.size_x, o.size_y, o.height));
    } else if (o.kind == "canopy") {
      // two convex solids, since an obstacle is one mesh for the LiDAR's face-plane test: the
      // trunk from below the ground to canopy_top, the foliage from canopy_base to canopy_top
      // (the mesh frame sits kObstacleSink below the ground at (x, y))
      add(name + "_trunk", cylinderMesh(o.trunk_radius, 0, o.canopy_top + kObstacleSink, true));
      add(name + "_canopy", cylinderMesh(o.canopy_radius, o.canopy_base + kObstacleSink,
                                         o.canopy_top + kObstacleSink, true));
    } else {
      add(name, loadMesh());
    }
  }
  if (t.obstacles.size() > static_cast<size_t>(engine::kMaxObstacles))
    throw InputError(spec.file + ": terrain: " + std::to_string(t.obstacles.size()) +
                     " obstacles (the file's and scenario.terrain.obstacles' together); expected "
                     "at most " +
                     std::to_string(engine::kMaxObstacles));
  return t;
}

namespace {

// The vehicle must be able to stand where it starts. The plane through its wheel contacts
// (engine::restingPose) tilted beyond a static limit tips it over while it settles, before the
// planner runs: a start across a 60 degree flank is bad input, not a tip-over. (A rim can still
// tip a vehicle whose contact plane is within the limits: this is geometry, not the settle.)
void checkStance(const ScenarioSpec& spec, const engine::Terrain& terrain) {
  const Eigen::Isometry3d rest = engine::restingPose(terrain, spec.vehicle, spec.start);
  const double pitch = radToDeg(std::asin(std::clamp(rest.linear()(2, 0), -1.0, 1.0)));
  const double roll = radToDeg(std::asin(std::clamp(rest.linear()(2, 1), -1.0, 1.0)));
  const engine::VehicleStatics st = engine::computeStatics(spec.vehicle);
  const engine::VehicleDef& v = spec.vehicle;
  const double nose_down_deg = radToDeg(std::atan((v.wheelbase / 2 - v.com_x) / v.com_height));
  std::string why;
  char buf[160];
  if (pitch >= st.pitch_over_deg) {
    std::snprintf(buf, sizeof buf, "%.1f deg nose-up (it pitches over from %.1f)", pitch,
                  st.pitch_over_deg);
    why = buf;
  } else if (-pitch >= nose_down_deg) {
    std::snprintf(buf, sizeof buf, "%.1f deg nose-down (it pitches over from %.1f)", -pitch,
                  nose_down_deg);
    why = buf;
  } else if (std::fabs(roll) >= st.tip_deg) {
    std::snprintf(buf, sizeof buf, "%.1f deg sideways (it tips from %.1f)", std::fabs(roll),
                  st.tip_deg);
    why = buf;
  }
  if (why.empty()) return;
  std::snprintf(buf, sizeof buf, " yaw %.3f", spec.start.yaw);
  throw InputError(spec.file + ": start " + fmtXY(spec.start.x, spec.start.y) + buf +
                   ": the ground under the vehicle's wheels tilts " + why +
                   "; expected a start where the vehicle can stand");
}

}  // namespace

void checkPoses(const ScenarioSpec& spec, const engine::Terrain& terrain) {
  auto onGround = [&](const Eigen::Vector2d& p, const std::string& what) {
    if (std::isnan(engine::groundHeight(terrain, p.x(), p.y()))) {
      const engine::TerrainStats st = engine::terrainStats(terrain);
      throw InputError(spec.file + ": " + what + " " + fmtXY(p.x(), p.y()) +
                       " is off the terrain (expected x in [" + std::to_string(st.min_xy.x()) +
                       ", " + std::to_string(st.max_xy.x()) + "], y in [" +
                       std::to_string(st.min_xy.y()) + ", " + std::to_string(st.max_xy.y()) + "])");
    }
  };
  // an obstacle whose underside is above the vehicle's roof there (a canopy) leaves room
  const double roof = spec.vehicle.height;
  auto clearOfObstacles = [&](const Eigen::Vector2d& p, const std::string& what, double clearance) {
    const double ground = engine::groundHeight(terrain, p.x(), p.y());
    for (const engine::Obstacle& o : terrain.obstacles) {
      const Eigen::AlignedBox3d box = worldBox(o.mesh, o.pose);
      if (box.min().z() > ground + roof) continue;
      const Eigen::AlignedBox2d footprint(box.min().head<2>(), box.max().head<2>());
      if (footprint.exteriorDistance(p) <= clearance)
        throw InputError(spec.file + ": " + what + " " + fmtXY(p.x(), p.y()) +
                         " is inside obstacle '" + o.name + "' (expected a free spot)");
    }
  };
  const Eigen::Vector2d start(spec.start.x, spec.start.y);
  onGround(start, "start");
  clearOfObstacles(start, "start", kStartClearance);
  try {  // the whole footprint on the ground, not only its centre
    engine::placeOnGround(terrain, spec.vehicle, spec.start);
  } catch (const InputError& e) {
    throw InputError(spec.file + ": " + e.what());
  }
  checkStance(spec, terrain);
  for (size_t i = 0; i < spec.goals.size(); ++i) {
    const std::string what =
        spec.goals.size() == 1 ? "goal" : "goals[" + std::to_string(i + 1) + "]";
    onGround(spec.goals[i], what);
    clearOfObstacles(spec.goals[i], what, 0.0);
  }
}

}  // namespace hapsim::scenarios
