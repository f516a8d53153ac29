// hapsim bench render: what pictures cost, side by side with the physics they picture.
//   frame_ms      ms per 1024² frame (hills terrain, trajectory, a planner-sized overlay), PNG
//   included render_share  share of a run's wall time spent rendering when a frame is drawn every
//   simulated
//                 second: (wall with frames - wall without) / wall with frames, on the demo's
//                 physics (the default vehicle on the hills terrain). Target <= 0.10.

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/hapsim/assets.h"
#include "apps/hapsim/commands.h"
#include "apps/hapsim/render_run.h"
#include "engine/terrain_io.h"
#include "engine/vehicle_sim.h"
#include "render/output.h"
#include "render/renderer.h"

namespace hapsim::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchRenderOptions {
  int size = 1024;        // px
  int frames = 10;        // timed frames (median)
  double sim_s = 30;      // simulated seconds of the share measurement
  double every_s = 1.0;   // a frame every this many simulated seconds
  int msaa = kFrameMsaa;  // multisampling of the frames (final.png uses kFinalMsaa)
  std::string layers = "all";
  bool json = false;
};

constexpr int kWarmupFrames = 2;
constexpr int kFinalFrames = 5;
constexpr int kShareRepeats = 3;
constexpr double kTargetShare = 0.10;
// the synthetic planner overlay: about what a HAP tree holds in a 12 m window
constexpr int kTreeNodes = 1500, kHazards = 40, kCandidates = 30;
constexpr int kSpiralNeighbour = 21;

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

// the drive: the demo's diagonal with a gentle weave
engine::DriveCommand drive(double t) { return {0.8, 0.3 * std::sin(0.4 * t)}; }

// a deterministic tree-like overlay (no RNG: nodes on a golden-angle spiral, each linked to a
// near neighbour closer to the root)
planner::DrawList plannerOverlay(const Eigen::Vector2d& centre) {
  planner::DrawList d;
  planner::LineList edges{{}, planner::palette::kTree, 1.0f, "tree"};
  std::vector<Eigen::Vector3d> nodes;
  for (int i = 0; i < kTreeNodes; ++i) {
    const double r = 0.16 * std::sqrt(double(i)), a = i * 2.39996;
    nodes.emplace_back(centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), 0.0);
    if (i > 0) {
      // on a golden-angle spiral node i - 21 is a near neighbour: edges ~0.3 m, like RRT steps
      edges.points.push_back(nodes[i]);
      edges.points.push_back(nodes[i >= kSpiralNeighbour ? i - kSpiralNeighbour : 0]);
    }
  }
  d.lines.push_back(edges);
  for (int i = 0; i < kHazards; ++i)
    d.discs.push_back(
        {nodes[(i * 37) % kTreeNodes], 0.8, planner::palette::kHazard, true, "hazards"});
  planner::PointSet cands{{}, planner::palette::kCandidate, 6.0f, "candidates"};
  for (int i = 0; i < kCandidates; ++i) cands.points.push_back(nodes[kTreeNodes - 1 - i * 7]);
  d.points.push_back(cands);
  planner::Polyline path{{}, planner::palette::kPath, 3.0f, false, "path"};
  for (int i = 0; i < 20; ++i)
    path.points.push_back(nodes[static_cast<size_t>(i * i * 3) % kTreeNodes]);
  d.polylines.push_back(path);
  return d;
}

int runBench(const BenchRenderOptions& o) {
  const engine::Terrain terrain = engine::loadTerrain(assetPath("terrain/hills.ply"));
  const engine::VehicleDef vehicle = engine::defaultScout2();
  render::Scene scene;
  scene.terrain = terrainRaster(terrain);
  scene.obstacles = obstacleMarks(terrain);
  scene.header.scenario = "bench render";
  const Eigen::Vector2d start(-13, -13);
  scene.start = Eigen::Vector3d(start.x(), start.y(), 0);
  scene.goal = Eigen::Vector3d(13, 13, 0);
  render::RenderOptions ro;
  ro.width = ro.height = o.size;
  ro.msaa_samples = o.msaa;
  ro.layers = render::LayerSet::parse(o.layers);

  const auto t_ctx = Clock::now();
  render::Renderer renderer;
  const double context_ms = ms(Clock::now() - t_ctx);
  const std::string tmp =
      (fs::temp_directory_path() / ("hapsim-bench-render-" + std::to_string(::getpid()))).string();
  fs::create_directories(tmp);

  // 1. frame cost on a full scene: a 1300-sample trajectory and the planner overlay
  for (int i = 0; i < 1300; ++i) {
    const double s = i / 1300.0;
    scene.trajectory.push_back({i * 0.1, {-13 + 26 * s, -13 + 26 * s + 3 * std::sin(6 * s), 1.5}});
  }
  scene.vehicle = render::Footprint{{13, 13}, M_PI / 4, vehicle.length, vehicle.width};
  scene.overlays = plannerOverlay({0, 0});
  std::vector<double> render_ms, png_ms, frame_ms;
  const auto t_first = Clock::now();
  render::Image first = renderer.render(scene, ro);
  const double first_frame_ms = ms(Clock::now() - t_first);
  for (int i = 0; i < kWarmupFrames + o.frames; ++i) {
    const auto t0 = Clock::now();
    render::Image img = renderer.render(scene, ro);
    const auto t1 = Clock::now();
    render::writePng(tmp + "/frame.png", img);
    const auto t2 = Clock::now();
    if (i < kWarmupFrames) continue;
    render_ms.push_back(ms(t1 - t0));
    png_ms.push_back(ms(t2 - t1));
    frame_ms.push_back(ms(t2 - t0));
  }
  const double png_kb = fs::file_size(tmp + "/frame.png") / 1024.0;
  // the final picture's quality (multisampled), for comparison
  std::vector<double> final_ms;
  {
    render::RenderOptions fo = ro;
    fo.msaa_samples = kFinalMsaa;
    for (int i = 0; i < kWarmupFrames + std::min(o.frames, kFinalFrames); ++i) {
      const auto t0 = Clock::now();
      render::writePng(tmp + "/final.png", renderer.render(scene, fo));
      if (i >= kWarmupFrames) final_ms.push_back(ms(Clock::now() - t0));
    }
  }

  // 2. share of a run: the same physics without and with a frame every every_s of sim time
  auto run = [&](int mode) {  // 0 physics only, 1 frames written off-thread (as runs do), 2 all on
                              // this thread
    engine::VehicleSim sim(terrain, vehicle, {start.x(), start.y(), M_PI / 4});
    render::Scene s = scene;
    s.trajectory.clear();
    s.overlays = plannerOverlay(start);
    std::unique_ptr<render::FrameWriter> frames;
    if (mode == 1) frames = std::make_unique<render::FrameWriter>(tmp + "/frames", o.every_s);
    double next = 0;
    int count = 0;
    const auto t0 = Clock::now();
    while (sim.time() < o.sim_s) {
      sim.vehicle().setCommand(drive(sim.time()));
      sim.step();
      const auto& m = sim.monitor().last();
      if (mode == 0) continue;
      if (s.trajectory.empty() || m.t - s.trajectory.back().t >= 0.1)
        s.trajectory.push_back({m.t, m.position});
      if (m.t + 1e-9 < next) continue;
      next += o.every_s;
      s.vehicle = render::Footprint{m.position.head<2>(), m.yaw, vehicle.length, vehicle.width};
      s.header.time_s = m.t;
      render::Image img = renderer.render(s, ro);
      if (mode == 1)
        frames->add(m.t, std::move(img));
      else
        render::writePng(tmp + "/serial.png", img);
      ++count;
    }
    if (frames) frames->finish();
    return std::make_pair(std::chrono::duration<double>(Clock::now() - t0).count(), count);
  };
  // the three cases interleaved, median of kShareRepeats each: other load on the machine drifts
  std::vector<double> walls[3];
  int n_frames = 0;
  for (int rep = 0; rep < kShareRepeats; ++rep)
    for (int mode = 0; mode < 3; ++mode) {
      const auto [wall, count] = run(mode);
      walls[mode].push_back(wall);
      if (mode == 1) n_frames = count;
    }
  const double wall_physics = median(walls[0]), wall_frames = median(walls[1]),
               wall_serial = median(walls[2]);
  fs::remove_all(tmp);
  const double share = std::max(0.0, (wall_frames - wall_physics) / wall_frames);
  const double share_serial = std::max(0.0, (wall_serial - wall_physics) / wall_serial);

  const nlohmann::json out = {
      {"renderer", renderer.description()},
      {"size_px", o.size},
      {"msaa_samples", o.msaa},
      {"frame_ms", median(frame_ms)},
      {"render_ms", median(render_ms)},
      {"png_ms", median(png_ms)},
      {"png_kb", png_kb},
      {"final_frame_ms", median(final_ms)},
      {"final_msaa_samples", kFinalMsaa},
      {"png_share_of_frame", median(png_ms) / median(frame_ms)},
      {"context_ms", context_ms},
      {"first_frame_ms", first_frame_ms},
      {"scene",
       {{"terrain_samples", scene.terrain.nx * scene.terrain.ny},
        {"trajectory_points", 1300},
        {"tree_nodes", kTreeNodes},
        {"hazards", kHazards}}},
      {"render_share", share},
      {"render_share_target", kTargetShare},
      {"render_share_ok", share <= kTargetShare},
      {"render_share_png_on_sim_thread", share_serial},
      {"share_run",
       {{"sim_s", o.sim_s},
        {"frame_every_s", o.every_s},
        {"frames", n_frames},
        {"wall_physics_s", wall_physics},
        {"wall_with_frames_s", wall_frames},
        {"wall_frames_on_sim_thread_s", wall_serial},
        {"physics_ms_per_sim_s", 1000 * wall_physics / o.sim_s}}},
  };
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("renderer      %s\n", renderer.description().c_str());
    std::printf("frame         %.1f ms per %dx%d frame (render %.1f ms + PNG %.1f ms, %.0f KB)\n",
                median(frame_ms), o.size, o.size, median(render_ms), median(png_ms), png_kb);
    std::printf("final.png     %.1f ms with %dx MSAA\n", median(final_ms), kFinalMsaa);
    std::printf("physics       %.1f ms wall per sim second\n", 1000 * wall_physics / o.sim_s);
    std::printf(
        "render_share  %.3f with a frame every %.1f sim s, PNG off the sim thread (target <= "
        "%.2f)\n",
        share, o.every_s, kTargetShare);
    std::printf("              %.3f with PNG on the sim thread\n", share_serial);
  }
  return kExitOk;
}

}  // namespace

void addBenchRenderCommand(CLI::App& bench, Runner& run) {
  auto o = std::make_shared<BenchRenderOptions>();
  auto* cmd = bench.add_subcommand(
      "render", "Headless frame cost (incl. PNG) and the share of a run spent rendering");
  cmd->add_option("--size", o->size, "Frame side (px)")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  cmd->add_option("--frames", o->frames, "Timed frames (median)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--sim-s", o->sim_s, "Simulated seconds of the share run")
      ->check(CLI::Range(1.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--every", o->every_s, "Sim seconds between frames in the share run")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  cmd->add_option("--msaa", o->msaa, "Multisampling (0: none)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  cmd->add_option("--layers", o->layers, "Layers drawn (as hapsim demo --layers)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &run] { run = [o] { return runBench(*o); }; });
}

}  // namespace hapsim::cli
