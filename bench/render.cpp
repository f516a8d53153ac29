// bench render: what pictures cost, side by side with the runs they picture.
//   frame_ms      ms per 1024² frame (hills terrain, trajectory, a planner-sized overlay), PNG
//                 included (every band compressed), on one thread
//   demo_frames   the same for the demo's own frames, drawn one after another after a run
//   render_share  share of a real run's wall time spent on pictures when a frame is drawn every
//                 simulated second: (wall with frames - wall without) / wall with frames, on the
//                 demo scenario with live frames as `hapsim demo --frames-every 1` draws them;
//                 the median over the repeats, each a pair of runs back to back. Target <= 0.10.

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "apps/hapsim/render_run.h"
#include "bench/bench.h"
#include "bench/thread_pinning.h"
#include "core/draw_list.h"
#include "core/stats.h"
#include "engine/terrain_io.h"
#include "engine/vehicle_sim.h"
#include "planner/draw_planner.h"
#include "render/output.h"
#include "render/renderer.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using cli::kFinalMsaa;

constexpr int kWarmupFrames = 2;
constexpr int kFinalFrames = 5;
constexpr double kTargetShare = 0.10;
// the synthetic planner overlay: about what a HAP tree holds in a 12 m window
constexpr int kTreeNodes = 1500, kHazards = 40, kCandidates = 30;
constexpr int kSpiralNeighbour = 21;
constexpr int kTrajectoryPoints = 1300;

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
double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
// the upper median, NaN for none
double median(std::vector<double> v) { return quantileAtIndex(std::move(v), 0.5, NAN); }

// the drive: the demo's diagonal with a gentle weave
engine::DriveCommand drive(double t) { return {0.8, 0.3 * std::sin(0.4 * t)}; }

// a deterministic tree-like overlay (no RNG: nodes on a golden-angle spiral, each linked to a
// near neighbour closer to the root)
DrawList plannerOverlay(const Eigen::Vector2d& centre) {
  DrawList d;
  LineList edges{{}, planner::palette::kTree, 1.0f, "tree"};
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
  PointSet cands{{}, planner::palette::kCandidate, 6.0f, "candidates"};
  for (int i = 0; i < kCandidates; ++i) cands.points.push_back(nodes[kTreeNodes - 1 - i * 7]);
  d.points.push_back(cands);
  Polyline path{{}, planner::palette::kPath, 3.0f, false, "path"};
  for (int i = 0; i < 20; ++i)
    path.points.push_back(nodes[static_cast<size_t>(i * i * 3) % kTreeNodes]);
  d.polylines.push_back(path);
  return d;
}

// What every part measures on: the hills with a full synthetic scene (a long trajectory, the
// vehicle, the planner overlay), the frame options and a scratch folder.
struct Setup {
  engine::Terrain terrain;
  engine::VehicleDef vehicle = engine::defaultScout2();
  Eigen::Vector2d start{-13, -13};
  render::Scene scene;
  render::RenderOptions ro;
  std::string tmp;
};

Setup setUp(const RenderOptions& o) {
  Setup b;
  b.terrain = engine::loadTerrain(o.terrain);
  b.scene.terrain = cli::terrainRaster(b.terrain);
  b.scene.obstacles = cli::obstacleMarks(b.terrain);
  b.scene.header.scenario = "bench render";
  b.scene.start = Eigen::Vector3d(b.start.x(), b.start.y(), 0);
  b.scene.goal = Eigen::Vector3d(13, 13, 0);
  b.ro.width = b.ro.height = o.size;
  b.ro.msaa_samples = o.msaa;
  b.ro.frame_cache = true;  // as a run's frames (only without multisampling)
  b.ro.layers = render::LayerSet::parse(o.layers);
  b.tmp =
      (fs::temp_directory_path() / ("hapsim-bench-render-" + std::to_string(::getpid()))).string();
  fs::create_directories(b.tmp);
  return b;
}

// the full scene: a 1300-sample trajectory, the vehicle at the goal and the planner overlay
void fillScene(Setup& b) {
  for (int i = 0; i < kTrajectoryPoints; ++i) {
    const double s = i / static_cast<double>(kTrajectoryPoints);
    b.scene.trajectory.push_back(
        {i * 0.1, {-13 + 26 * s, -13 + 26 * s + 3 * std::sin(6 * s), 1.5}});
  }
  b.scene.vehicle = render::Footprint{{13, 13}, M_PI / 4, b.vehicle.length, b.vehicle.width};
  b.scene.overlays = plannerOverlay({0, 0});
}

// 1. frame cost on the full scene, and the final picture's quality (multisampled) beside it
struct FrameCost {
  double first_frame_ms = 0;
  std::vector<double> render_ms, png_ms, frame_ms, frame_cpu_ms, final_ms;
  double png_kb = 0;
};

FrameCost frameCost(render::Renderer& renderer, const Setup& b, int frames) {
  FrameCost c;
  // every timed frame compresses all its PNG bands (a writer reset each time), although the
  // scene does not change: a run's frames keep the bands that did not change (png_bands_...)
  render::PngWriter png;
  const auto t_first = Clock::now();
  render::Image first = renderer.render(b.scene, b.ro);
  c.first_frame_ms = ms(Clock::now() - t_first);
  for (int i = 0; i < kWarmupFrames + frames; ++i) {
    const double cpu0 = processCpuMs();
    const auto t0 = Clock::now();
    render::Image img = renderer.render(b.scene, b.ro);
    const auto t1 = Clock::now();
    png.reset();
    png.write(b.tmp + "/frame.png", img);
    const auto t2 = Clock::now();
    if (i < kWarmupFrames) continue;
    c.render_ms.push_back(ms(t1 - t0));
    c.png_ms.push_back(ms(t2 - t1));
    c.frame_ms.push_back(ms(t2 - t0));
    c.frame_cpu_ms.push_back(processCpuMs() - cpu0);
  }
  c.png_kb = fs::file_size(b.tmp + "/frame.png") / 1024.0;
  render::RenderOptions fo = b.ro;
  fo.msaa_samples = kFinalMsaa;
  for (int i = 0; i < kWarmupFrames + std::min(frames, kFinalFrames); ++i) {
    const auto t0 = Clock::now();
    png.reset();
    png.write(b.tmp + "/final.png", renderer.render(b.scene, fo));
    if (i >= kWarmupFrames) c.final_ms.push_back(ms(Clock::now() - t0));
  }
  return c;
}

// 2. share of a real run: the demo scenario (sensing + planning on the second thread) without
// frames, with live frames as `hapsim demo --frames-every 1` draws them (captured at each frame
// time, drawn and written on a background thread), and with the same frames drawn and written in
// line on the simulation thread. Wall time runs from the first step to the last frame on disk;
// the three runs must give the same trajectory hash.
enum Frames { kNoFrames = 0, kLiveFrames = 1, kInLineFrames = 2 };

struct ShareRuns {
  std::vector<double> walls[3], cpu[3], cores[3];  // per Frames, every run in order
  int frames = 0;                                  // of a live-frames run
  double sim_s = 0;
  double bands_share = 0;   // of the live frames' PNG bands, the share compressed
  bool pin_failed = false;  // --pin-threads could not place a thread
  std::set<std::string> hashes;
};

void shareRun(render::Renderer& renderer, const Setup& b, const RenderOptions& o, Frames mode,
              const std::vector<int>& cpus, ShareRuns& out) {
  cli::RenderRunOptions live_options;
  live_options.layers = o.layers;
  live_options.size = o.size;
  live_options.frames_every = o.every_s;
  scenarios::Scenario sc = scenarios::loadScenario(o.scenario_path);
  const cli::RunPicture picture = cli::runPicture(sc);
  scenarios::RunObserver obs;
  std::unique_ptr<render::FrameRenderer> frames;
  int count = 0;
  if (mode == kLiveFrames)
    frames = cli::attachFrames(obs, b.tmp + "/run", picture, sc.spec.name, live_options);
  render::Scene base = cli::baseScene(picture, sc.spec.name);
  if (mode == kInLineFrames) {
    obs.frame_every_s = o.every_s;
    obs.frame = [&](const scenarios::RunView& v, bool) {
      render::applyFrame(base, cli::captureFrame(v));
      render::writePng(b.tmp + "/in_line.png", renderer.render(base, b.ro));
      ++count;
    };
  }
  // pinned once every thread of the run exists: at its first step
  if (o.pin_threads) {
    obs.progress_every_s = 1e9;
    obs.progress = [&](const scenarios::RunView&) {
      if (!pinRunThreads(cpus)) out.pin_failed = true;
    };
  }
  const double cpu0 = processCpuMs();
  const auto t0 = Clock::now();
  const scenarios::RunRecord rec = scenarios::runScenario(sc, obs);
  if (o.pin_threads) setThreadCpus(callingThread(), cpus);
  if (frames)
    frames->finish(), count = frames->count(), out.bands_share = frames->bandsCompressedShare();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu_s = (processCpuMs() - cpu0) / 1000;
  out.hashes.insert(rec.result["trajectory_hash"].get<std::string>());
  out.walls[mode].push_back(wall);
  out.cpu[mode].push_back(cpu_s);
  out.cores[mode].push_back(cpu_s / wall);
  if (mode == kLiveFrames) out.frames = count, out.sim_s = rec.result["sim_time_s"].get<double>();
}

// the three cases interleaved, the median of o.repeats each: other load on the machine drifts
ShareRuns shareRuns(render::Renderer& renderer, const Setup& b, const RenderOptions& o) {
  ShareRuns runs;
  const std::vector<int> cpus = allowedCpus();  // what a pinned run's threads go back to
  for (int rep = 0; rep < o.repeats; ++rep)
    for (Frames mode : {kNoFrames, kLiveFrames, kInLineFrames})
      shareRun(renderer, b, o, mode, cpus, runs);
  return runs;
}

// each repeat's share from its own runs, back to back: the machine's speed drifts over a bench
// (other load, the host) as much as the share itself, and a pair sees one speed
std::vector<double> pairShares(const ShareRuns& runs, Frames mode) {
  std::vector<double> shares;
  for (std::size_t rep = 0; rep < runs.walls[mode].size(); ++rep)
    shares.push_back(std::max(
        0.0, (runs.walls[mode][rep] - runs.walls[kNoFrames][rep]) / runs.walls[mode][rep]));
  return shares;
}

// 3. the demo's own frames, captured in one more run and then drawn and written one after another
// on this thread with nothing else running: their cost without the run's threads beside them
// (frame_ms is a synthetic frame with every PNG band compressed)
struct DemoFrames {
  std::vector<double> frame_ms, cpu_ms, render_ms, png_ms;
  double bands = 0, bands_compressed = 0;
};

DemoFrames demoFrames(render::Renderer& renderer, const Setup& b, const RenderOptions& o) {
  DemoFrames d;
  if (o.repeats == 0) return d;
  scenarios::Scenario sc = scenarios::loadScenario(o.scenario_path);
  const cli::RunPicture picture = cli::runPicture(sc);
  std::vector<render::FrameState> states;
  scenarios::RunObserver obs;
  obs.frame_every_s = o.every_s;
  obs.frame = [&](const scenarios::RunView& v, bool) { states.push_back(cli::captureFrame(v)); };
  scenarios::runScenario(sc, obs);
  render::Scene base = cli::baseScene(picture, sc.spec.name);
  render::PngWriter writer;
  render::Image img;
  for (size_t i = 0; i < states.size(); ++i) {
    const double cpu0 = processCpuMs();
    const auto t0 = Clock::now();
    render::applyFrame(base, std::move(states[i]));
    renderer.render(base, b.ro, img);
    const auto t1 = Clock::now();
    writer.write(b.tmp + "/demo_frame.png", img);
    const auto t2 = Clock::now();
    if (i == 0) continue;  // draws the base layer
    d.frame_ms.push_back(ms(t2 - t0));
    d.render_ms.push_back(ms(t1 - t0));
    d.png_ms.push_back(ms(t2 - t1));
    d.cpu_ms.push_back(processCpuMs() - cpu0);
    d.bands += writer.bands(), d.bands_compressed += writer.bandsCompressed();
  }
  return d;
}

// 4. the same share on bare physics (the default vehicle on the hills, sim_s, no sensing or
// planning, so no core is left over): the worst case
double physicsRun(const Setup& b, const RenderOptions& o, bool with_frames) {
  engine::VehicleSim sim(b.terrain, b.vehicle, {b.start.x(), b.start.y(), M_PI / 4});
  std::unique_ptr<render::FrameRenderer> frames;
  render::Scene base = b.scene;
  base.trajectory.clear();
  base.overlays.clear();
  if (with_frames) frames = std::make_unique<render::FrameRenderer>(b.tmp + "/frames", base, b.ro);
  const DrawList overlay = plannerOverlay(b.start);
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
    f.vehicle = render::Footprint{m.position.head<2>(), m.yaw, b.vehicle.length, b.vehicle.width};
    f.overlays = overlay;
    frames->add(std::move(f));
  }
  if (frames) frames->finish();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct PhysicsShare {
  std::vector<double> walls[2];  // without, with frames
};

PhysicsShare physicsShare(const Setup& b, const RenderOptions& o) {
  PhysicsShare p;
  for (int rep = 0; rep < o.repeats; ++rep)
    for (int with = 0; with < 2; ++with) p.walls[with].push_back(physicsRun(b, o, with == 1));
  return p;
}

double shareOf(double with, double without) { return std::max(0.0, (with - without) / with); }

nlohmann::json frameJson(const FrameCost& c, const Setup& b, const RenderOptions& o) {
  return {{"size_px", o.size},
          {"msaa_samples", o.msaa},
          {"frame_ms", median(c.frame_ms)},
          {"frame_cpu_ms", median(c.frame_cpu_ms)},
          {"render_ms", median(c.render_ms)},
          {"png_ms", median(c.png_ms)},
          {"png_kb", c.png_kb},
          {"final_frame_ms", median(c.final_ms)},
          {"final_msaa_samples", kFinalMsaa},
          {"png_share_of_frame", median(c.png_ms) / median(c.frame_ms)},
          {"scene",
           {{"terrain_samples", b.scene.terrain.nx * b.scene.terrain.ny},
            {"trajectory_points", kTrajectoryPoints},
            {"tree_nodes", kTreeNodes},
            {"hazards", kHazards}}}};
}

nlohmann::json shareRunJson(const ShareRuns& r, const RenderOptions& o) {
  const double wall_run = median(r.walls[kNoFrames]);
  return {{"scenario", o.scenario},
          {"sim_s", r.sim_s},
          {"frame_every_s", o.every_s},
          {"frames", r.frames},
          {"png_bands_compressed_share", r.bands_share},
          {"repeats", o.repeats},
          {"same_trajectory_hash", r.hashes.size() == 1},
          {"pinned_threads", o.pin_threads && !r.pin_failed},
          {"wall_no_frames_s", wall_run},
          {"wall_live_frames_s", median(r.walls[kLiveFrames])},
          {"wall_frames_in_line_s", median(r.walls[kInLineFrames])},
          {"wall_ms_per_sim_s", 1000 * wall_run / r.sim_s},
          // every run, in order, and each pair's share: how much the machine moved
          {"walls_no_frames_s", r.walls[kNoFrames]},
          {"walls_live_frames_s", r.walls[kLiveFrames]},
          {"walls_frames_in_line_s", r.walls[kInLineFrames]},
          {"render_shares", pairShares(r, kLiveFrames)},
          // CPU time over wall time: how many of the machine's cores each case kept busy
          {"cpu_no_frames_s", median(r.cpu[kNoFrames])},
          {"cpu_live_frames_s", median(r.cpu[kLiveFrames])},
          {"cores_used_no_frames", median(r.cores[kNoFrames])},
          {"cores_used_live_frames", median(r.cores[kLiveFrames])},
          {"cores", std::thread::hardware_concurrency()},
          {"load_average_1min", loadAverage()}};
}

nlohmann::json demoFramesJson(const DemoFrames& d) {
  return {{"frames", d.frame_ms.size()},
          {"frame_ms", median(d.frame_ms)},
          {"frame_cpu_ms", median(d.cpu_ms)},
          {"render_ms", median(d.render_ms)},
          {"png_ms", median(d.png_ms)},
          {"png_bands_compressed_share", d.bands > 0 ? d.bands_compressed / d.bands : 0.0}};
}

// the shares: each pair's (median), the medians' (pairs broken up), in line, in CPU time (all
// threads: what the frames cost when no core is idle, hardly moved by other load on the machine,
// unlike the wall times) and on bare physics
nlohmann::json sharesJson(const ShareRuns& r, const PhysicsShare& p) {
  const double share = median(pairShares(r, kLiveFrames));
  return {{"render_share", share},
          {"render_share_target", kTargetShare},
          {"render_share_ok", share <= kTargetShare},
          {"render_share_of_medians",
           shareOf(median(r.walls[kLiveFrames]), median(r.walls[kNoFrames]))},
          {"render_share_in_line", median(pairShares(r, kInLineFrames))},
          {"render_cpu_share", shareOf(median(r.cpu[kLiveFrames]), median(r.cpu[kNoFrames]))},
          {"render_share_physics_only", shareOf(median(p.walls[1]), median(p.walls[0]))}};
}

nlohmann::json physicsJson(const PhysicsShare& p, const RenderOptions& o) {
  const double wall_physics = median(p.walls[0]);
  return {{"sim_s", o.sim_s},
          {"wall_physics_s", wall_physics},
          {"wall_with_frames_s", median(p.walls[1])},
          {"physics_ms_per_sim_s", 1000 * wall_physics / o.sim_s}};
}

}  // namespace

Result benchRender(const RenderOptions& o) {
  Setup b = setUp(o);
  const auto t_ctx = Clock::now();
  render::Renderer renderer;
  const double context_ms = ms(Clock::now() - t_ctx);
  fillScene(b);

  const FrameCost frame = frameCost(renderer, b, o.frames);
  const ShareRuns runs = shareRuns(renderer, b, o);
  const DemoFrames demo = demoFrames(renderer, b, o);
  const PhysicsShare physics = physicsShare(b, o);
  fs::remove_all(b.tmp);

  nlohmann::json j = {{"renderer", renderer.description()}};
  j.update(frameJson(frame, b, o));
  j["context_ms"] = context_ms;
  j["first_frame_ms"] = frame.first_frame_ms;
  j.update(sharesJson(runs, physics));
  j["share_run"] = shareRunJson(runs, o);
  j["demo_frames"] = demoFramesJson(demo);
  j["share_physics_only"] = physicsJson(physics, o);
  if (runs.hashes.size() > 1)
    return {j, "bench render: the runs with and without frames differ (trajectory hash)"};
  return {j, ""};
}

void printRenderSummary(const nlohmann::json& j) {
  const auto num = [&](const nlohmann::json& v) { return v.get<double>(); };
  const int size = j["size_px"].get<int>();
  std::printf("renderer      %s\n", j["renderer"].get<std::string>().c_str());
  std::printf("frame         %.1f ms per %dx%d frame (render %.1f ms + PNG %.1f ms, %.0f KB)\n",
              num(j["frame_ms"]), size, size, num(j["render_ms"]), num(j["png_ms"]),
              num(j["png_kb"]));
  std::printf("final.png     %.1f ms with %dx MSAA\n", num(j["final_frame_ms"]),
              j["final_msaa_samples"].get<int>());
  const nlohmann::json& run = j["share_run"];
  const int repeats = run["repeats"].get<int>();
  if (repeats == 0) {
    std::printf("(--repeats 0: no runs, so no demo frames and no shares)\n");
    return;
  }
  const nlohmann::json& demo = j["demo_frames"];
  std::printf(
      "demo frames   %.1f ms each (render %.1f ms + PNG %.1f ms), %zu of them drawn "
      "after the run\n",
      num(demo["frame_ms"]), num(demo["render_ms"]), num(demo["png_ms"]),
      demo["frames"].get<std::size_t>());
  std::printf("demo run      %.1f ms wall per sim second (%s, %.1f sim s, %d frames)\n",
              num(run["wall_ms_per_sim_s"]), run["scenario"].get<std::string>().c_str(),
              num(run["sim_s"]), run["frames"].get<int>());
  const std::vector<double> shares = run["render_shares"].get<std::vector<double>>();
  std::printf(
      "render_share  %.3f with a frame every %.1f sim s drawn live off the sim thread (target "
      "<= %.2f; %d pairs of runs, %.3f..%.3f%s)\n",
      num(j["render_share"]), num(run["frame_every_s"]), kTargetShare, repeats,
      shares.empty() ? 0.0 : *std::min_element(shares.begin(), shares.end()),
      shares.empty() ? 0.0 : *std::max_element(shares.begin(), shares.end()),
      run["pinned_threads"].get<bool>() ? ", threads pinned" : "");
  std::printf("              %.3f with the frames drawn and written on the sim thread\n",
              num(j["render_share_in_line"]));
  std::printf("              %.3f of the run's CPU time (all threads) with live frames\n",
              num(j["render_cpu_share"]));
  std::printf("              %.3f on bare physics (%.1f ms wall per sim second)\n",
              num(j["render_share_physics_only"]),
              num(j["share_physics_only"]["physics_ms_per_sim_s"]));
}

}  // namespace hapsim::bench
