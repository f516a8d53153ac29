#include "apps/hapsim/render_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "apps/hapsim/commands.h"
#include "core/input_error.h"
#include "core/units.h"
#include "engine/monitor.h"
#include "render/egl_context.h"
#include "render/output.h"
#include "render/renderer.h"
#include "render/report.h"

namespace hapsim::cli {
namespace {

namespace fs = std::filesystem;
constexpr double kMinFrameEvery = 0.05;  // s of sim: below it frames, not the run, take the time
constexpr double kDefaultVideoFrameEvery =
    1.0;  // s of sim time between frames when only --video is asked

// barycentric sampling of one triangle onto the raster (highest surface wins)
void rasterizeTriangle(render::HeightRaster& r, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                       const Eigen::Vector3f& c) {
  const double minx = std::min({a.x(), b.x(), c.x()}), maxx = std::max({a.x(), b.x(), c.x()});
  const double miny = std::min({a.y(), b.y(), c.y()}), maxy = std::max({a.y(), b.y(), c.y()});
  const int ix0 = std::max(0, static_cast<int>(std::ceil((minx - r.origin.x()) / r.dx)));
  const int ix1 = std::min(r.nx - 1, static_cast<int>(std::floor((maxx - r.origin.x()) / r.dx)));
  const int iy0 = std::max(0, static_cast<int>(std::ceil((miny - r.origin.y()) / r.dy)));
  const int iy1 = std::min(r.ny - 1, static_cast<int>(std::floor((maxy - r.origin.y()) / r.dy)));
  const double det = (b.y() - c.y()) * (a.x() - c.x()) + (c.x() - b.x()) * (a.y() - c.y());
  if (std::abs(det) < 1e-12) return;
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double x = r.origin.x() + ix * r.dx, y = r.origin.y() + iy * r.dy;
      const double l0 = ((b.y() - c.y()) * (x - c.x()) + (c.x() - b.x()) * (y - c.y())) / det;
      const double l1 = ((c.y() - a.y()) * (x - c.x()) + (a.x() - c.x()) * (y - c.y())) / det;
      const double l2 = 1 - l0 - l1;
      constexpr double kEdge = -1e-9;  // samples on shared edges belong to both triangles
      if (l0 < kEdge || l1 < kEdge || l2 < kEdge) continue;
      const float z = static_cast<float>(l0 * a.z() + l1 * b.z() + l2 * c.z());
      float& cell = r.z[static_cast<size_t>(iy) * r.nx + ix];
      if (!(cell >= z)) cell = z;  // NaN or lower
    }
}

// The scene of the whole run, as trajectory.csv holds it: its trajectory, the vehicle where it
// ended.
void setTrajectory(render::Scene& s, const std::vector<scenarios::TrajectorySample>& traj,
                   const RunPicture& pic) {
  s.trajectory.clear();
  for (const scenarios::TrajectorySample& sample : traj) {
    const scenarios::TrajectorySample r = scenarios::asWritten(sample);
    s.trajectory.push_back({r.t, {r.x, r.y, r.z}});
  }
  if (traj.empty()) return;
  const scenarios::TrajectorySample r = scenarios::asWritten(traj.back());
  const engine::VehicleDef def = pic.vehicle ? *pic.vehicle : engine::defaultScout2();
  s.vehicle = render::Footprint{{r.x, r.y}, r.yaw * kDegToRad, def.length, def.width};
  s.header.time_s = r.t;
}

// the record's explored mask as the renderer takes it
render::MaskRaster exploredRaster(const scenarios::RunRecord& rec) {
  render::MaskRaster m;
  m.nx = rec.explored_cols;
  m.ny = rec.explored_rows;
  m.dx = m.dy = rec.explored_resolution;
  m.origin = rec.explored_origin;
  m.value = rec.explored;
  return m;
}

}  // namespace

render::ReportLimits reportLimits(const engine::VehicleDef& vehicle) {
  const engine::MonitorDef monitor;
  const engine::VehicleStatics st = engine::computeStatics(vehicle);
  render::ReportLimits l;
  l.roll_limit_deg = monitor.roll_limit_deg;
  l.pitch_limit_deg = monitor.pitch_limit_deg;
  l.static_tip_deg = st.tip_deg;
  l.pitch_over_deg = st.pitch_over_deg;
  return l;
}

render::ReportLimits reportLimits(const nlohmann::json& result) {
  engine::VehicleDef def = engine::defaultScout2();
  const nlohmann::json* v = nullptr;
  if (result.contains("params") && result["params"].is_object() &&
      result["params"].contains("vehicle"))
    v = &result["params"]["vehicle"];
  if (v && v->is_object()) {
    // the fields the statics use
    const std::pair<const char*, double engine::VehicleDef::*> fields[] = {
        {"length", &engine::VehicleDef::length},
        {"width", &engine::VehicleDef::width},
        {"com_height", &engine::VehicleDef::com_height},
        {"com_x", &engine::VehicleDef::com_x},
        {"wheelbase", &engine::VehicleDef::wheelbase},
        {"track", &engine::VehicleDef::track},
        {"wheel_radius", &engine::VehicleDef::wheel_radius},
        {"wheel_width", &engine::VehicleDef::wheel_width},
        {"mass", &engine::VehicleDef::mass},
        {"motor_torque_max", &engine::VehicleDef::motor_torque_max}};
    for (const auto& [key, member] : fields)
      if (v->contains(key) && (*v)[key].is_number()) def.*member = (*v)[key].get<double>();
    if (v->contains("wheel_shape") && (*v)["wheel_shape"].is_string())
      def.wheel_shape = (*v)["wheel_shape"] == "sphere" ? engine::WheelShape::kSphere
                                                        : engine::WheelShape::kCylinder;
  }
  return reportLimits(def);
}

void addRenderOptions(CLI::App& cmd, RenderRunOptions& o) {
  cmd.add_flag("--no-render", o.no_render,
               "Skip all pictures (no EGL needed); report.html is still written");
  cmd.add_option("--layers", o.layers,
                 "Picture layers: all, or a comma list; -name removes one (e.g. all,-header)")
      ->check([](const std::string& spec) {
        try {
          render::LayerSet::parse(spec);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      })
      ->capture_default_str();
  cmd.add_option("--image-size", o.size, "final.png and frames are SIZE x SIZE px")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  cmd.add_option("--frames-every", o.frames_every,
                 "Write frames/NNNNNN.png every S sim seconds (0: none; else at least 0.05)")
      ->check([](const std::string& text) -> std::string {
        const double s = std::strtod(text.c_str(), nullptr);
        if (s == 0 || (s >= kMinFrameEvery && s <= 3600)) return "";
        return "expected 0 (no frames) or a period in [0.05, 3600] s, got " + text;
      });
  cmd.add_flag("--video", o.video,
               "Encode the frames into video.mp4 with ffmpeg (frames every 1 s unless set)");
  cmd.add_option("--video-fps", o.video_fps, "Frames per second of video.mp4")
      ->check(CLI::Range(1.0, 120.0))
      ->capture_default_str();
}

render::HeightRaster terrainRaster(const engine::Terrain& t) {
  render::HeightRaster r;
  if (t.grid) {
    const engine::HeightGrid& g = *t.grid;
    const int stride = std::max(1, (std::max(g.nx, g.ny) + kMaxRasterSide - 1) / kMaxRasterSide);
    r.nx = (g.nx - 1) / stride + 1;
    r.ny = (g.ny - 1) / stride + 1;
    r.dx = g.dx * stride;
    r.dy = g.dy * stride;
    r.origin = g.origin;
    r.z.resize(static_cast<size_t>(r.nx) * r.ny);
    for (int iy = 0; iy < r.ny; ++iy)
      for (int ix = 0; ix < r.nx; ++ix)
        r.z[static_cast<size_t>(iy) * r.nx + ix] = g.at(ix * stride, iy * stride);
    return r;
  }
  if (t.ground.vertices.empty()) return r;
  Eigen::Vector2f lo = t.ground.vertices[0].head<2>(), hi = lo;
  for (const auto& v : t.ground.vertices)
    lo = lo.cwiseMin(v.head<2>()), hi = hi.cwiseMax(v.head<2>());
  const double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (!(side > 0)) return r;
  const double step = side / (kMeshRasterSide - 1);
  r.dx = r.dy = step;
  r.origin = lo.cast<double>();
  r.nx = static_cast<int>(std::floor((hi.x() - lo.x()) / step)) + 1;
  r.ny = static_cast<int>(std::floor((hi.y() - lo.y()) / step)) + 1;
  r.z.assign(static_cast<size_t>(r.nx) * r.ny, std::numeric_limits<float>::quiet_NaN());
  for (const auto& tri : t.ground.triangles)
    rasterizeTriangle(r, t.ground.vertices[tri[0]], t.ground.vertices[tri[1]],
                      t.ground.vertices[tri[2]]);
  return r;
}

std::vector<render::ObstacleMark> obstacleMarks(const engine::Terrain& t) {
  std::vector<render::ObstacleMark> out;
  for (const engine::Obstacle& o : t.obstacles) {
    if (o.mesh.vertices.empty()) continue;
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    std::vector<Eigen::Vector2d> xy;
    for (const auto& v : o.mesh.vertices) {
      const Eigen::Vector3d w = o.pose * v.cast<double>();
      xy.push_back(w.head<2>());
      lo = lo.cwiseMin(w.head<2>());
      hi = hi.cwiseMax(w.head<2>());
    }
    const Eigen::Vector2d c = 0.5 * (lo + hi);
    double r = 0;
    for (const auto& p : xy) r = std::max(r, (p - c).norm());
    out.push_back({c, r});
  }
  return out;
}

RunPicture runPicture(const scenarios::Scenario& sc) {
  return {&sc.terrain, &sc.spec.vehicle, {sc.spec.start.x, sc.spec.start.y}, sc.spec.goals.back()};
}

double frameEvery(const RenderRunOptions& o) {
  return o.frames_every > 0 ? o.frames_every : (o.video ? kDefaultVideoFrameEvery : 0);
}

render::Scene baseScene(const RunPicture& pic, const std::string& scenario) {
  render::Scene scene;
  if (pic.terrain) {
    scene.terrain = terrainRaster(*pic.terrain);
    scene.obstacles = obstacleMarks(*pic.terrain);
  }
  scene.start = Eigen::Vector3d(pic.start.x(), pic.start.y(), 0);
  scene.goal = Eigen::Vector3d(pic.goal.x(), pic.goal.y(), 0);
  scene.header.scenario = scenario;
  return scene;
}

render::FrameState captureFrame(const scenarios::RunView& v) {
  render::FrameState f;
  const engine::VehicleSample& now = v.sim.monitor().last();
  f.t = now.t;
  f.trajectory.reserve(v.trajectory.size() + 1);
  for (const scenarios::TrajectorySample& r : v.trajectory)
    f.trajectory.push_back({r.t, {r.x, r.y, r.z}});
  f.trajectory.push_back({now.t, now.position});
  f.vehicle = render::Footprint{now.position.head<2>(), now.yaw, v.spec.vehicle.length,
                                v.spec.vehicle.width};
  v.planner.draw(v.plan, f.overlays, &v.map);
  f.explored.nx = v.map.exploredCols();
  f.explored.ny = v.map.exploredRows();
  f.explored.dx = f.explored.dy = v.map.resolution();
  f.explored.origin = v.map.exploredOrigin();
  f.explored.value = v.map.explored();
  f.outcome = v.outcome;
  return f;
}

std::unique_ptr<render::FrameRenderer> attachFrames(scenarios::RunObserver& obs,
                                                    const std::string& dir, const RunPicture& pic,
                                                    const std::string& scenario,
                                                    const RenderRunOptions& o) {
  const double every = frameEvery(o);
  if (o.no_render || !(every > 0)) return nullptr;
  render::RenderOptions ro;
  ro.width = ro.height = o.size;
  ro.msaa_samples = kFrameMsaa;
  ro.frame_cache = true;  // frames differ little: draw only what changed
  try {
    ro.layers = render::LayerSet::parse(o.layers);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--") + e.what());
  }
  auto frames =
      std::make_unique<render::FrameRenderer>(dir + "/frames", baseScene(pic, scenario), ro);
  obs.frame_every_s = every;
  obs.frame = [f = frames.get()](const scenarios::RunView& v, bool) { f->add(captureFrame(v)); };
  return frames;
}

int renderRun(const std::string& dir, const RunPicture& pic, const scenarios::RunRecord& rec,
              const RenderRunOptions& o, bool quiet) {
  render::LayerSet layers;
  try {
    layers = render::LayerSet::parse(o.layers);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--") + e.what());
  }
  const render::ReportLimits limits =
      pic.vehicle ? reportLimits(*pic.vehicle) : render::ReportLimits{};
  // pictures of an earlier run in this folder would no longer match it
  if (!pic.frames) fs::remove_all(dir + "/frames");
  if (o.no_render || !o.video) fs::remove(dir + "/video.mp4");
  if (o.no_render) {
    fs::remove(dir + "/final.png");
    render::writeRunReport(dir, limits, "No picture: the run was made with --no-render.",
                           &rec.result);
    return kExitOk;
  }
  render::Scene scene = baseScene(pic, rec.result.value("scenario", std::string()));
  render::RenderOptions ro;
  ro.width = ro.height = o.size;
  ro.layers = layers;
  int exit_code = kExitOk;
  std::string note;
  try {
    if (pic.frames) {
      pic.frames->finish();
      if (!quiet)
        std::printf("render: %d frames in %s\n", pic.frames->count(), pic.frames->dir().c_str());
      if (o.video) {
        const render::VideoResult v =
            render::encodeVideo(pic.frames->dir(), dir + "/video.mp4", o.video_fps);
        if (!quiet || !v.ok) std::fprintf(v.ok ? stdout : stderr, "%s\n", v.message.c_str());
      }
    }
    render::Renderer renderer;
    // the final picture: the whole trajectory, the outcome
    setTrajectory(scene, rec.trajectory, pic);
    scene.overlays = rec.overlays;
    scene.explored = exploredRaster(rec);
    scene.header.outcome = rec.outcome;
    scene.header.time_s = rec.result.value("sim_time_s", scene.header.time_s);
    ro.msaa_samples = kFinalMsaa;
    render::writePng(dir + "/final.png", renderer.render(scene, ro));
  } catch (const render::RenderError& e) {
    std::cerr << e.what() << "\n";
    note = std::string("No picture: ") + e.what();
    fs::remove(dir + "/final.png");
    fs::remove_all(dir + "/frames");
    exit_code = kExitInternal;
  }
  render::writeRunReport(dir, limits, note, &rec.result);
  return exit_code;
}

}  // namespace hapsim::cli
