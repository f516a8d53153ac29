// hapsim bench render: what pictures cost, side by side with the runs they picture.
//   frame_ms      ms per 1024² frame (hills terrain, trajectory, a planner-sized overlay), PNG
//                 included (every band compressed), on one thread
//   demo_frames   the same for the demo's own frames, drawn one after another after a run
//   render_share  share of a real run's wall time spent on pictures when a frame is drawn every
//                 simulated second: (wall with frames - wall without) / wall with frames, on the
//                 demo scenario with live frames as `hapsim demo --frames-every 1` draws them;
//                 the median over the repeats, each a pair of runs back to back. Target <= 0.10.

#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <tuple>

#include "apps/hapsim/assets.h"
#include "apps/hapsim/commands.h"
#include "apps/hapsim/render_run.h"
#include "core/stats.h"
#include "engine/terrain_io.h"
#include "engine/vehicle_sim.h"
#include "render/output.h"
#include "render/renderer.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchRenderOptions {
  int size = 1024;                    // px
  int frames = 10;                    // timed frames (median)
  double sim_s = 30;                  // simulated seconds of the bare-physics share measurement
  std::string scenario = "demo.lua";  // the real run of the share measurement
  int repeats = 5;                    // runs of each case (median)
  double every_s = 1.0;               // a frame every this many simulated seconds
  int msaa = kFrameMsaa;              // multisampling of the frames (final.png uses kFinalMsaa)
  std::string layers = "all";
  bool pin_threads = false;  // the share runs' threads on two fixed CPUs (pinRunThreads)
  bool json = false;
};

constexpr int kWarmupFrames = 2;
constexpr int kFinalFrames = 5;
constexpr double kTargetShare = 0.10;
// the synthetic planner overlay: about what a HAP tree holds in a 12 m window
constexpr int kTreeNodes = 1500, kHazards = 40, kCandidates = 30;
constexpr int kSpiralNeighbour = 21;

// CPU time of the whole process, all threads (Mesa's rasterizer threads included) (ms): unlike
// wall time it hardly moves with other load on the machine
double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}
// the machine's 1-minute load average: other programs' demand, beside this bench's
double loadAverage() {
  double l[1] = {NAN};
  return getloadavg(l, 1) == 1 ? l[0] : NAN;
}
// The CPUs this process may run on, in order.
std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}
bool setThreadCpus(pid_t tid, const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) CPU_SET(c, &set);
  return sched_setaffinity(tid, sizeof set, &set) == 0;
}
// --pin-threads: the calling thread (the run's simulation) on the first allowed CPU and every
// other thread of the process (sensing and planning, frames, Mesa's) on the second, so the share
// measures the frames and not where the kernel put the threads: some kernels (this project's VMs)
// now and then run two busy threads on one CPU while the other idles, which moves a run's wall
// time by up to 30 %. False (nothing changed) with fewer than two CPUs.
bool pinRunThreads(const std::vector<int>& cpus) {
  if (cpus.size() < 2) return false;
  const auto self = static_cast<pid_t>(::syscall(SYS_gettid));
  bool ok = true;
  for (const auto& task : fs::directory_iterator("/proc/self/task")) {
    const auto tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    ok = setThreadCpus(tid, {tid == self ? cpus[0] : cpus[1]}) && ok;
  }
  return ok;
}
double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
// the upper median, NaN for none
double median(std::vector<double> v) { return quantileAtIndex(std::move(v), 0.5, NAN); }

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
  ro.frame_cache = true;  // as a run's frames (only without multisampling)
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
  // every timed frame compresses all its PNG bands (a writer reset each time), although the
  // scene does not change: a run's frames keep the bands that did not change (png_bands_...)
  render::PngWriter png;
  std::vector<double> render_ms, png_ms, frame_ms, frame_cpu_ms;
  const auto t_first = Clock::now();
  render::Image first = renderer.render(scene, ro);
  const double first_frame_ms = ms(Clock::now() - t_first);
  for (int i = 0; i < kWarmupFrames + o.frames; ++i) {
    const double cpu0 = processCpuMs();
    const auto t0 = Clock::now();
    render::Image img = renderer.render(scene, ro);
    const auto t1 = Clock::now();
    png.reset();
    png.write(tmp + "/frame.png", img);
    const auto t2 = Clock::now();
    if (i < kWarmupFrames) continue;
    render_ms.push_back(ms(t1 - t0));
    png_ms.push_back(ms(t2 - t1));
    frame_ms.push_back(ms(t2 - t0));
    frame_cpu_ms.push_back(processCpuMs() - cpu0);
  }
  const double png_kb = fs::file_size(tmp + "/frame.png") / 1024.0;
  // the final picture's quality (multisampled), for comparison
  std::vector<double> final_ms;
  {
    render::RenderOptions fo = ro;
    fo.msaa_samples = kFinalMsaa;
    for (int i = 0; i < kWarmupFrames + std::min(o.frames, kFinalFrames); ++i) {
      const auto t0 = Clock::now();
      png.reset();
      png.write(tmp + "/final.png", renderer.render(scene, fo));
      if (i >= kWarmupFrames) final_ms.push_back(ms(Clock::now() - t0));
    }
  }

  // 2. share of a real run: the demo scenario (scenarios/demo.lua, sensing + planning on the
  // second thread) without frames, with live frames as `hapsim demo --frames-every 1` draws them
  // (captured at each frame time, drawn and written on a background thread), and with the same
  // frames drawn and written in line on the simulation thread. Wall time runs from the first
  // step to the last frame on disk; the three runs must give the same trajectory hash.
  RenderRunOptions live_options;
  live_options.layers = o.layers;
  live_options.size = o.size;
  live_options.frames_every = o.every_s;
  std::set<std::string> hashes;
  double bands_share = 0;   // of the live frames' PNG bands, the share compressed
  bool pin_failed = false;  // --pin-threads could not place a thread
  const std::vector<int> cpus = allowedCpus();  // what a pinned run's threads go back to
  auto demoRun = [&](int mode) {  // 0 no frames, 1 live frames off-thread, 2 frames in line
    scenarios::Scenario sc = scenarios::loadScenario(scenarioPath(o.scenario));
    const RunPicture picture = runPicture(sc);
    scenarios::RunObserver obs;
    std::unique_ptr<render::FrameRenderer> frames;
    int count = 0;
    const std::string dir = tmp + "/run";
    if (mode == 1) frames = attachFrames(obs, dir, picture, sc.spec.name, live_options);
    render::Scene base = baseScene(picture, sc.spec.name);
    if (mode == 2) {
      obs.frame_every_s = o.every_s;
      obs.frame = [&](const scenarios::RunView& v, bool) {
        render::applyFrame(base, captureFrame(v));
        render::writePng(tmp + "/in_line.png", renderer.render(base, ro));
        ++count;
      };
    }
    // pinned once every thread of the run exists: at its first step
    if (o.pin_threads) {
      obs.progress_every_s = 1e9;
      obs.progress = [&](const scenarios::RunView&) {
        if (!pinRunThreads(cpus)) pin_failed = true;
      };
    }
    const double cpu0 = processCpuMs();
    const auto t0 = Clock::now();
    const scenarios::RunRecord rec = scenarios::runScenario(sc, obs);
    if (o.pin_threads) setThreadCpus(static_cast<pid_t>(::syscall(SYS_gettid)), cpus);
    if (frames)
      frames->finish(), count = frames->count(), bands_share = frames->bandsCompressedShare();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu_s = (processCpuMs() - cpu0) / 1000;
    hashes.insert(rec.result["trajectory_hash"].get<std::string>());
    return std::make_tuple(wall, count, rec.result["sim_time_s"].get<double>(), cpu_s);
  };
  // the three cases interleaved, the median of o.repeats each: other load on the machine drifts
  std::vector<double> run_walls[3], run_cpu[3], run_cores[3];
  int run_frames = 0;
  double run_sim_s = 0;
  for (int rep = 0; rep < o.repeats; ++rep)
    for (int mode = 0; mode < 3; ++mode) {
      const auto [wall, count, sim_s, cpu_s] = demoRun(mode);
      run_walls[mode].push_back(wall);
      run_cpu[mode].push_back(cpu_s);
      run_cores[mode].push_back(cpu_s / wall);
      if (mode == 1) run_frames = count, run_sim_s = sim_s;
    }
  const double wall_run = median(run_walls[0]), wall_live = median(run_walls[1]),
               wall_in_line = median(run_walls[2]);
  // each repeat's share from its own runs, back to back: the machine's speed drifts by ±10 %
  // over a bench (other load, the host), as much as the share itself, and a pair sees one speed
  auto pairShares = [&](int mode) {
    std::vector<double> shares;
    for (int rep = 0; rep < o.repeats; ++rep)
      shares.push_back(
          std::max(0.0, (run_walls[mode][rep] - run_walls[0][rep]) / run_walls[mode][rep]));
    return shares;
  };
  const std::vector<double> shares = pairShares(1), shares_in_line = pairShares(2);
  const double share = median(shares), share_in_line = median(shares_in_line);
  // the former measure: the medians' share (pairs broken up), beside it for comparison
  const double share_of_medians = std::max(0.0, (wall_live - wall_run) / wall_live);
  // the demo's own frames, captured in one more run and then drawn and written one after another
  // on this thread with nothing else running: their cost without the run's threads beside them
  // (the frame_ms above is a synthetic frame with every PNG band compressed)
  std::vector<double> demo_ms, demo_cpu_ms, demo_render_ms, demo_png_ms;
  double demo_bands = 0, demo_bands_compressed = 0;
  if (o.repeats > 0) {
    scenarios::Scenario sc = scenarios::loadScenario(scenarioPath(o.scenario));
    const RunPicture picture = runPicture(sc);
    std::vector<render::FrameState> states;
    scenarios::RunObserver obs;
    obs.frame_every_s = o.every_s;
    obs.frame = [&](const scenarios::RunView& v, bool) { states.push_back(captureFrame(v)); };
    scenarios::runScenario(sc, obs);
    render::Scene base = baseScene(picture, sc.spec.name);
    render::PngWriter writer;
    render::Image img;
    for (size_t i = 0; i < states.size(); ++i) {
      const double cpu0 = processCpuMs();
      const auto t0 = Clock::now();
      render::applyFrame(base, std::move(states[i]));
      renderer.render(base, ro, img);
      const auto t1 = Clock::now();
      writer.write(tmp + "/demo_frame.png", img);
      const auto t2 = Clock::now();
      if (i == 0) continue;  // draws the base layer
      demo_ms.push_back(ms(t2 - t0));
      demo_render_ms.push_back(ms(t1 - t0));
      demo_png_ms.push_back(ms(t2 - t1));
      demo_cpu_ms.push_back(processCpuMs() - cpu0);
      demo_bands += writer.bands(), demo_bands_compressed += writer.bandsCompressed();
    }
  }

  // the same in CPU time (all threads): what the frames cost when no core is idle, and hardly
  // moved by other load on the machine, unlike the wall times
  const double cpu_run = median(run_cpu[0]), cpu_live = median(run_cpu[1]);
  const double cpu_share = std::max(0.0, (cpu_live - cpu_run) / cpu_live);

  // 3. the same on bare physics (the default vehicle on the hills, sim_s, no sensing or planning,
  // so no core is left over): the worst case, and the measure used before the real run's
  const auto physicsRun = [&](bool with_frames) {
    engine::VehicleSim sim(terrain, vehicle, {start.x(), start.y(), M_PI / 4});
    std::unique_ptr<render::FrameRenderer> frames;
    render::Scene base = scene;
    base.trajectory.clear();
    base.overlays.clear();
    if (with_frames) frames = std::make_unique<render::FrameRenderer>(tmp + "/frames", base, ro);
    const planner::DrawList overlay = plannerOverlay(start);
    std::vector<render::TrajectoryPoint> traj;
    double next = 0;
    const auto t0 = Clock::now();
    while (sim.time() < o.sim_s) {
      sim.vehicle().setCommand(drive(sim.time()));
      sim.step();
      if (!frames) continue;
      const auto& m = sim.monitor().last();
      if (traj.empty() || m.t - traj.back().t >= 0.1) traj.push_back({m.t, m.position});
      if (m.t + 1e-9 < next) continue;
      next += o.every_s;
      render::FrameState f;
      f.t = m.t;
      f.trajectory = traj;
      f.vehicle = render::Footprint{m.position.head<2>(), m.yaw, vehicle.length, vehicle.width};
      f.overlays = overlay;
      frames->add(std::move(f));
    }
    if (frames) frames->finish();
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  std::vector<double> phys_walls[2];
  for (int rep = 0; rep < o.repeats; ++rep)
    for (int with = 0; with < 2; ++with) phys_walls[with].push_back(physicsRun(with == 1));
  const double wall_physics = median(phys_walls[0]), wall_physics_frames = median(phys_walls[1]);
  const double share_physics =
      std::max(0.0, (wall_physics_frames - wall_physics) / wall_physics_frames);
  fs::remove_all(tmp);

  const nlohmann::json out = {
      {"renderer", renderer.description()},
      {"size_px", o.size},
      {"msaa_samples", o.msaa},
      {"frame_ms", median(frame_ms)},
      {"frame_cpu_ms", median(frame_cpu_ms)},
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
      {"render_share_of_medians", share_of_medians},
      {"render_share_in_line", share_in_line},
      {"render_cpu_share", cpu_share},
      {"render_share_physics_only", share_physics},
      {"share_run",
       {{"scenario", o.scenario},
        {"sim_s", run_sim_s},
        {"frame_every_s", o.every_s},
        {"frames", run_frames},
        {"png_bands_compressed_share", bands_share},
        {"repeats", o.repeats},
        {"same_trajectory_hash", hashes.size() == 1},
        {"pinned_threads", o.pin_threads && !pin_failed},
        {"wall_no_frames_s", wall_run},
        {"wall_live_frames_s", wall_live},
        {"wall_frames_in_line_s", wall_in_line},
        {"wall_ms_per_sim_s", 1000 * wall_run / run_sim_s},
        // every run, in order, and each pair's share: how much the machine moved
        {"walls_no_frames_s", run_walls[0]},
        {"walls_live_frames_s", run_walls[1]},
        {"walls_frames_in_line_s", run_walls[2]},
        {"render_shares", shares},
        // CPU time over wall time: how many of the machine's cores each case kept busy
        {"cpu_no_frames_s", cpu_run},
        {"cpu_live_frames_s", cpu_live},
        {"cores_used_no_frames", median(run_cores[0])},
        {"cores_used_live_frames", median(run_cores[1])},
        {"cores", std::thread::hardware_concurrency()},
        {"load_average_1min", loadAverage()}}},
      {"demo_frames",
       {{"frames", demo_ms.size()},
        {"frame_ms", median(demo_ms)},
        {"frame_cpu_ms", median(demo_cpu_ms)},
        {"render_ms", median(demo_render_ms)},
        {"png_ms", median(demo_png_ms)},
        {"png_bands_compressed_share", demo_bands > 0 ? demo_bands_compressed / demo_bands : 0.0}}},
      {"share_physics_only",
       {{"sim_s", o.sim_s},
        {"wall_physics_s", wall_physics},
        {"wall_with_frames_s", wall_physics_frames},
        {"physics_ms_per_sim_s", 1000 * wall_physics / o.sim_s}}},
  };
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("renderer      %s\n", renderer.description().c_str());
    std::printf("frame         %.1f ms per %dx%d frame (render %.1f ms + PNG %.1f ms, %.0f KB)\n",
                median(frame_ms), o.size, o.size, median(render_ms), median(png_ms), png_kb);
    std::printf("final.png     %.1f ms with %dx MSAA\n", median(final_ms), kFinalMsaa);
    if (o.repeats == 0) {
      std::printf("(--repeats 0: no runs, so no demo frames and no shares)\n");
      return kExitOk;
    }
    std::printf(
        "demo frames   %.1f ms each (render %.1f ms + PNG %.1f ms), %zu of them drawn "
        "after the run\n",
        median(demo_ms), median(demo_render_ms), median(demo_png_ms), demo_ms.size());
    std::printf("demo run      %.1f ms wall per sim second (%s, %.1f sim s, %d frames)\n",
                1000 * wall_run / run_sim_s, o.scenario.c_str(), run_sim_s, run_frames);
    std::printf(
        "render_share  %.3f with a frame every %.1f sim s drawn live off the sim thread (target "
        "<= %.2f; %d pairs of runs, %.3f..%.3f%s)\n",
        share, o.every_s, kTargetShare, o.repeats,
        shares.empty() ? 0.0 : *std::min_element(shares.begin(), shares.end()),
        shares.empty() ? 0.0 : *std::max_element(shares.begin(), shares.end()),
        o.pin_threads && !pin_failed ? ", threads pinned" : "");
    std::printf("              %.3f with the frames drawn and written on the sim thread\n",
                share_in_line);
    std::printf("              %.3f of the run's CPU time (all threads) with live frames\n",
                cpu_share);
    std::printf("              %.3f on bare physics (%.1f ms wall per sim second)\n", share_physics,
                1000 * wall_physics / o.sim_s);
  }
  if (hashes.size() > 1) {
    std::cerr << "bench render: the runs with and without frames differ (trajectory hash)\n";
    return kExitInternal;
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
  cmd->add_option("--sim-s", o->sim_s, "Simulated seconds of the bare-physics share run")
      ->check(CLI::Range(1.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--scenario", o->scenario, "Scenario of the share run (in scenarios/)")
      ->capture_default_str();
  cmd->add_option("--repeats", o->repeats,
                  "Runs of each case in the share measurement (median); 0: frame cost only")
      ->check(CLI::Range(0, 20))
      ->capture_default_str();
  cmd->add_option("--every", o->every_s, "Sim seconds between frames in the share run")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  cmd->add_option("--msaa", o->msaa, "Multisampling (0: none)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  cmd->add_option("--layers", o->layers, "Layers drawn (as hapsim demo --layers)")
      ->capture_default_str();
  cmd->add_flag("--pin-threads", o->pin_threads,
                "Share runs: the simulation thread on one CPU, the others on a second");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &run] { run = [o] { return runBench(*o); }; });
}

}  // namespace hapsim::cli
