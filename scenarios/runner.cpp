#include "scenarios/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <utility>
#include <variant>

#include "core/hash.h"
#include "core/input_error.h"
#include "core/stats.h"
#include "core/thread_cpu.h"
#include "core/units.h"
#include "engine/fp_env.h"
#include "engine/lidar.h"
#include "engine/ray_caster.h"
#include "engine/terrain_stats.h"
#include "engine/version.h"
#include "planner/follower.h"
#include "planner/operating_area.h"
#include "planner/registry.h"
#include "scenarios/atomic_file.h"
#include "scenarios/drive_session.h"
#include "scenarios/json_io.h"
#include "scenarios/sensing.h"
#include "scenarios/tick_worker.h"
#include "scenarios/truth_grid.h"

namespace hapsim::scenarios {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// LiDAR ray threads: one, since the loop runs sensing on the second core beside physics
constexpr int kRayThreads = 1;

// the outcome_reason of an unreachable run: the planner's reason and its evidence
std::string unreachableReason(const planner::Plan& plan, const planner::HapParams& p,
                              double planner_period) {
  char buf[200];
  switch (plan.unreachable) {
    case planner::UnreachableReason::goal_in_hazard:
      std::snprintf(buf, sizeof buf, "the goal lies in a hazard bubble (closest approach %.1f m)",
                    plan.closest_approach);
      break;
    case planner::UnreachableReason::no_progress:
      std::snprintf(buf, sizeof buf,
                    "no progress: the closest approach to the goal, %.1f m, did not shrink by "
                    "%.1f m in %.0f s",
                    plan.closest_approach, p.progress_min_distance,
                    p.progress_patience * planner_period);
      break;
    case planner::UnreachableReason::goal_unseen:
      std::snprintf(buf, sizeof buf,
                    "the goal's ground stayed unseen though the robot had it in view from every "
                    "side, walled in within %.1f m (closest approach %.1f m)",
                    p.goal_island_radius, plan.closest_approach);
      break;
    default:
      std::snprintf(buf, sizeof buf,
                    "no subgoal for %.0f s: nothing the tree reaches is left to explore (closest "
                    "approach %.1f m)",
                    p.no_frontier_patience * planner_period, plan.closest_approach);
      break;
  }
  return buf;
}

const char* kindName(planner::SubgoalKind k) {
  switch (k) {
    case planner::SubgoalKind::none:
      return "none";
    case planner::SubgoalKind::local:
      return "local";
    case planner::SubgoalKind::global:
      return "global";
    case planner::SubgoalKind::goal:
      return "goal";
  }
  return "none";
}

const char* eventName(planner::PlanEventType e) {
  switch (e) {
    case planner::PlanEventType::subgoal_chosen:
      return "subgoal_chosen";
    case planner::PlanEventType::mode_switch:
      return "mode_switch";
    case planner::PlanEventType::hazard_marked:
      return "hazard_marked";
    case planner::PlanEventType::subgoal_reached:
      return "subgoal_reached";
    case planner::PlanEventType::root_changed:
      return "root_changed";
    case planner::PlanEventType::tree_reset:
      return "tree_reset";
    case planner::PlanEventType::unreachable:
      return "unreachable";
  }
  return "unknown";
}

// adds the calling thread's CPU time over the scope to `*slot` (s); nothing when slot is null
class CpuScope {
 public:
  explicit CpuScope(double* slot) : slot_(slot), t0_ms_(slot ? threadCpuMs() : 0.0) {}
  ~CpuScope() {
    if (slot_) *slot_ += (threadCpuMs() - t0_ms_) * 1e-3;
  }
  CpuScope(const CpuScope&) = delete;
  CpuScope& operator=(const CpuScope&) = delete;

 private:
  double* slot_;
  double t0_ms_;
};

// a number, or null when it is not defined for the run
nlohmann::json numberOrNull(bool defined, double v) {
  return defined && std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// success weighted by path length (Anderson et al. 2018): S * l / max(p, l)
double spl(bool reached, double oracle_m, double path_m) {
  if (!reached) return 0.0;
  const double d = std::max(path_m, oracle_m);
  return d > 0.0 ? oracle_m / d : 1.0;
}

// what a reproduction of the run needs (engine/version.h), and the Lua that ran the scenario
nlohmann::json provenanceJson() {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& [key, value] : provenance()) p[key] = value;
  p["lua"] = luaRelease();
  return p;
}

nlohmann::json paramsJson(const ScenarioSpec& s) {
  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : s.goals) goals.push_back({{"x", g.x()}, {"y", g.y()}});
  return {
      {"terrain", s.terrain.generate ? "generated:" + s.terrain.generate->kind : s.terrain.file},
      {"terrain_friction", s.terrain.friction},
      {"obstacles_added", s.terrain.obstacles.size()},
      {"start", {{"x", s.start.x}, {"y", s.start.y}, {"yaw", s.start.yaw}}},
      {"goals", goals},
      {"goal_tolerance", s.goal_tolerance},
      {"vehicle", toJson(s.vehicle)},
      {"lidar", toJson(s.lidar)},
      {"map", toJson(s.map)},
      {"planner",
       [&] {
         PlannerSpec eff = s.planner;
         eff.params = planner::effectiveParams(s.planner.name, s.planner.params);
         return toJson(eff);
       }()},
      {"limits",
       {{"sim_time_s", s.limits.sim_time_s},
        {"roll_limit_deg", s.limits.monitor.roll_limit_deg},
        {"pitch_limit_deg", s.limits.monitor.pitch_limit_deg},
        {"stuck_window_s", s.limits.monitor.stuck_window_s},
        {"stuck_distance_m", s.limits.monitor.stuck_distance_m}}},
      {"tick_every_s", s.tick_every_s}};
}

// one run's mutable state
class Loop {
 public:
  Loop(Scenario& sc, const RunObserver& obs, const LoopRates& rates, const engine::WorldDef& world)
      : sc_(sc),
        spec_(sc.spec),
        obs_(obs),
        rates_(rates),
        drive_(sc.terrain, spec_.vehicle, spec_.start, spec_.planner.follower, world,
               spec_.limits.monitor, rates.follower_period),
        caster_(sc.terrain, kRayThreads),
        fence_(terrainFence(sc.terrain)),
        area_(operatingArea(fence_)),
        sensing_(spec_.lidar, spec_.map, spec_.vehicle, fence_.area, {spec_.start.x, spec_.start.y},
                 exploredBox(sc.terrain)),
        planner_(planner::makePlanner(spec_.planner.name, spec_.planner.params)),
        rng_(spec_.seed) {
    control_.sim = &drive_.sim();
    control_.goal = spec_.goals.front();
    // the terrain's extent as a mission's fence: the planner and the follower keep inside it
    planner_->setOperatingArea(area_);
    if (PlannerTrace* trace = obs_.planner_trace) {
      trace->planner = spec_.planner.name;
      trace->params = spec_.planner.params;
      trace->operating_area = area_;
      trace->ticks.clear();
    }
    drive_.follower().setEdgeCheck(spec_.planner.params);
    drive_.follower().setOperatingArea(area_);
    record_.planner_csv =
        "t,tree_nodes,tree_nodes_created,graph_vertices,graph_edges,hazards,planner_bytes,tick_"
        "ms\n";
  }

  // what a script kept of the run refuses to be used (its SimControl goes with the loop)
  ~Loop() {
    if (sc_.hooks) sc_.hooks->ended();
  }
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  RunRecord run();

 private:
  static Eigen::AlignedBox2d exploredBox(const engine::Terrain& t) {
    const engine::TerrainStats st = engine::terrainStats(t);
    return Eigen::AlignedBox2d(st.min_xy, st.max_xy);
  }
  engine::VehicleSim& sim() { return drive_.sim(); }
  const engine::VehicleSim& sim() const { return drive_.sim(); }
  // sensing into `out` (the planner's view) from the vehicle's base pose at scan time
  void sense(const Eigen::Isometry3d& base, GridMap& out);
  // one planner tick on `view` into next_plan_ (and its wall time into next_ms_)
  void tick(const GridMap& view, const planner::Pose2& pose, const Eigen::Vector2d& goal);
  // main thread: makes the last tick's plan and view current; logs its stats and events
  void adopt();
  // pipelined mode: waits for the worker (rethrowing what it threw) and adopts its result
  void joinWorker();
  void logSample();
  // records an event of the run at the current sim time and hands it to the scenario's hooks
  void event(const char* type, std::vector<std::pair<std::string, RunEvent::Value>> fields);
  // the profile field `m` when profiling, else null (for CpuScope)
  double* prof(double LoopProfile::*m) const {
    return obs_.profile ? &(obs_.profile->*m) : nullptr;
  }
  RunView view() const {
    return {spec_, sc_.terrain,        sim(),         sensing_.map(), *planner_,
            plan_, record_.trajectory, control_.goal, outcome_};
  }

  Scenario& sc_;
  const ScenarioSpec& spec_;
  const RunObserver& obs_;
  LoopRates rates_;
  DriveSession drive_;  // physics, the settle and the follower at their rates
  engine::RayCaster caster_;
  Fence fence_;                             // the terrain's extent as a mission's fence
  planner::OperatingArea area_;             // the same, as the planner and the follower take it
  Sensing sensing_;                         // LiDAR -> elevation map -> the planner's view
  GridMap planner_map_{1, 1, 1.0, {0, 0}};  // the sensed view the planner is given
  GridMap back_map_{1, 1, 1.0, {0, 0}};     // the next view, built while physics runs
  planner::Plan next_plan_;                 // the next plan, likewise
  double next_ms_ = 0, next_t_ = 0;         // its tick's wall time (ms) and sim time (s)
  double next_cpu_ms_ = 0;                  // its tick's thread CPU time (ms)
  std::unique_ptr<planner::Planner> planner_;
  Rng rng_;
  planner::Plan plan_;
  SimControl control_;
  RunRecord record_;
  std::optional<Outcome> outcome_;  // none while the run goes on
  std::string outcome_reason_;
  // the plan's reason when the outcome was decided: the pipelined planner may adopt one more plan
  // before the result is written
  planner::UnreachableReason unreachable_reason_ = planner::UnreachableReason::none;
  size_t goal_index_ = 0;
  Fnv1a traj_hash_;
  double path_length_ = 0;
  double closest_approach_ = kInfinity;  // to the current goal, over the run (m)
  std::vector<double> tick_ms_, tick_cpu_ms_;
  size_t peak_nodes_ = 0, peak_bytes_ = 0;
  int next_known_ = 0;
  double next_explored_ = 0;
  int subgoals_ = 0;
  // sensing + planning for one tick, beside physics; last, so that a run ended by an error waits
  // for the tick in flight before the state it uses goes
  TickWorker worker_;
};

void Loop::sense(const Eigen::Isometry3d& base, GridMap& out) {
  {
    CpuScope timer(prof(&LoopProfile::lidar_s));
    sensing_.scan(caster_, base, &rng_);
  }
  CpuScope timer(prof(&LoopProfile::map_s));
  sensing_.update(base, out);
  next_known_ = sensing_.map().knownCells();
  next_explored_ = sensing_.map().exploredFraction();
}

void Loop::tick(const GridMap& view, const planner::Pose2& pose, const Eigen::Vector2d& goal) {
  PlannerTrace* trace = obs_.planner_trace;
  if (trace) {  // the inputs, copied before the clocks start
    PlannerTickRecord& r = trace->ticks.emplace_back();
    r.t = next_t_;
    r.map = view;
    r.pose = pose;
    r.goal = goal;
    r.budget = spec_.planner.budget;
    r.rng_before = rng_;
  }
  const auto t0 = std::chrono::steady_clock::now();  // wall time for the tick_ms statistic only
  const double cpu0 = threadCpuMs();                 // and CPU time for planner_cpu_ms
  next_plan_ = planner_->tick(view, pose, goal, spec_.planner.budget, rng_);
  next_cpu_ms_ = threadCpuMs() - cpu0;
  if (obs_.profile) obs_.profile->planner_s += next_cpu_ms_ * 1e-3, ++obs_.profile->ticks;
  next_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (trace) {  // what came out, for the replay's check
    PlannerTickRecord& r = trace->ticks.back();
    r.rng_after = rng_;
    r.plan_hash = planHash(next_plan_);
    r.cpu_ms = next_cpu_ms_;
    r.wall_ms = next_ms_;
  }
}

void Loop::adopt() {
  plan_ = std::move(next_plan_);
  control_.planner_stats = plan_.stats;
  control_.known_cells = next_known_;
  control_.explored_fraction = next_explored_;
  tick_ms_.push_back(next_ms_);
  tick_cpu_ms_.push_back(next_cpu_ms_);
  const planner::PlanStats& st = plan_.stats;
  peak_nodes_ = std::max(peak_nodes_, st.tree_nodes);
  peak_bytes_ = std::max(peak_bytes_, st.bytes);
  char row[256];
  std::snprintf(row, sizeof row, "%.3f,%zu,%llu,%zu,%zu,%zu,%zu,%.4f\n", next_t_, st.tree_nodes,
                static_cast<unsigned long long>(st.tree_nodes_created), st.graph_vertices,
                st.graph_edges, st.hazards, st.bytes, next_ms_);
  record_.planner_csv += row;
  for (const planner::PlanEvent& e : plan_.events) {
    if (e.type == planner::PlanEventType::root_changed) continue;  // every 0.5 m: too chatty
    if (e.type == planner::PlanEventType::subgoal_chosen) ++subgoals_;
    event(eventName(e.type), {{"kind", std::string(kindName(e.kind))},
                              {"x", e.xy.x()},
                              {"y", e.xy.y()},
                              {"value", e.value}});
  }
}

void Loop::joinWorker() {
  if (!worker_.posted()) return;
  {
    const auto w0 = std::chrono::steady_clock::now();
    worker_.wait();
    if (obs_.profile)
      obs_.profile->wait_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
  std::swap(planner_map_, back_map_);
  adopt();
}

void Loop::logSample() {
  const engine::VehicleSample& s = sim().monitor().last();
  const TrajectorySample row{s.t,
                             s.position.x(),
                             s.position.y(),
                             s.position.z(),
                             s.roll * kRadToDeg,
                             s.pitch * kRadToDeg,
                             s.yaw * kRadToDeg,
                             s.v,
                             s.omega,
                             s.ltr};
  record_.trajectory.push_back(row);
  traj_hash_.value(row);
}

void Loop::event(const char* type, std::vector<std::pair<std::string, RunEvent::Value>> fields) {
  const RunEvent e{sim().time(), type, std::move(fields)};
  nlohmann::json line = {{"t", e.t}, {"type", e.type}};
  for (const auto& [key, value] : e.fields)
    std::visit([&line, &k = key](const auto& v) { line[k] = v; }, value);
  record_.events_jsonl += line.dump() + "\n";
  if (sc_.hooks) sc_.hooks->event(control_, e);
}

RunRecord Loop::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  CpuScope main_cpu(prof(&LoopProfile::main_cpu_s));
  const long sense_every = drive_.stepsEvery(1.0 / spec_.lidar.rate_hz);
  const long plan_every = drive_.stepsEvery(rates_.planner_period);
  const long log_every = drive_.stepsEvery(rates_.log_period);
  const long tick_every = drive_.stepsEvery(spec_.tick_every_s);
  double next_frame_t = 0;  // sim time of the next frame observer call (s)
  const long progress_every =
      obs_.progress_every_s > 0 ? drive_.stepsEvery(obs_.progress_every_s) : 0;
  const long max_steps = std::lround(spec_.limits.sim_time_s / drive_.dt());

  // the yardstick: the true terrain at the map's resolution, the oracle's shortest feasible path
  // through the goals with the scenario's feasibility check (computed once, before any tick)
  const auto oracle0 = std::chrono::steady_clock::now();
  std::shared_ptr<const GridMap> truth = sampleTruth(caster_, fence_, spec_.map.resolution);
  const OracleLength oracle = oracleLength(*truth, {spec_.start.x, spec_.start.y}, spec_.goals,
                                           spec_.goal_tolerance, spec_.planner.params);
  const double oracle_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - oracle0).count();
  if (planner_->usesGroundTruth()) {
    planner_->setGroundTruth(truth);
    if (obs_.planner_trace) obs_.planner_trace->ground_truth = truth;
  }

  // the vehicle is dropped onto the terrain and settles before sensing, planning and callbacks
  // start; the settle is part of the run's sim time
  {
    CpuScope timer(prof(&LoopProfile::physics_s));
    drive_.settle(kSettleS);
  }

  if (sc_.hooks) sc_.hooks->start(control_);
  Eigen::Vector2d last_xy = sim().monitor().last().position.head<2>();
  // Sensing and planning for the tick at step k run on a worker thread while physics advances to
  // the next tick, whose plan they become (a fixed one-period latency, so runs stay bit-identical
  // whatever the thread timing). With a LiDAR rate other than the planner's, both run in line.
  const bool pipelined = sense_every == plan_every;
  // frame observers see the map and the planner only while no worker runs: in pipelined mode
  // right after joining it, so a frame shows the plan being followed from then on. Read-only:
  // frames never change the run.
  auto frameIfDue = [&](double t) {
    if (!obs_.frame || !(obs_.frame_every_s > 0) || t + 1e-9 < next_frame_t) return;
    obs_.frame(view(), false);
    while (next_frame_t <= t + 1e-9) next_frame_t += obs_.frame_every_s;
  };
  for (long step = 0; !outcome_; ++step) {
    const double t = sim().time();
    if (pipelined && step % plan_every == 0) {
      joinWorker();
      frameIfDue(t);
      const Eigen::Isometry3d base = sim().vehicle().basePose();
      const planner::Pose2 pose = drive_.pose();
      const Eigen::Vector2d goal = control_.goal;
      next_t_ = t;
      worker_.post([this, base, pose, goal] {
        sense(base, back_map_);
        tick(back_map_, pose, goal);
      });
    } else if (!pipelined) {
      if (step % sense_every == 0) sense(sim().vehicle().basePose(), planner_map_);
      if (step % plan_every == 0) {
        next_t_ = t;
        tick(planner_map_, drive_.pose(), control_.goal);
        adopt();
      }
    }
    if (drive_.followerDue()) {
      CpuScope timer(prof(&LoopProfile::follower_s));
      drive_.follow(plan_.path, &planner_map_);
    }
    {
      CpuScope timer(prof(&LoopProfile::logging_s));
      if (step % log_every == 0) logSample();
      if (sc_.hooks && step % tick_every == 0) sc_.hooks->tick(control_, t);
    }
    if (!pipelined) frameIfDue(t);
    if (progress_every && step % progress_every == 0 && obs_.progress) {
      CpuScope timer(prof(&LoopProfile::logging_s));
      obs_.progress(view());
    }

    {
      CpuScope timer(prof(&LoopProfile::physics_s));
      drive_.step();
    }
    const engine::VehicleSample& s = sim().monitor().last();
    path_length_ += (s.position.head<2>() - last_xy).norm();
    last_xy = s.position.head<2>();
    closest_approach_ = std::min(closest_approach_, (last_xy - control_.goal).norm());

    // outcomes, most specific first
    if (sim().monitor().outcome()) {
      outcome_ = sim().monitor().outcome();
      outcome_reason_ = sim().monitor().reason();
    } else if (control_.stop_outcome) {
      outcome_ = control_.stop_outcome;
      outcome_reason_ = "sim.stop() from the script";
    } else if ((s.position.head<2>() - control_.goal).norm() < spec_.goal_tolerance) {
      event("goal_reached", {{"x", control_.goal.x()},
                             {"y", control_.goal.y()},
                             {"index", static_cast<int>(goal_index_ + 1)}});
      if (++goal_index_ < spec_.goals.size())
        control_.goal = spec_.goals[goal_index_], closest_approach_ = kInfinity;
      else
        outcome_ = Outcome::reached, outcome_reason_ = "within goal_tolerance of the last goal";
    } else if (plan_.status == planner::PlanStatus::unreachable) {
      outcome_ = Outcome::unreachable;
      unreachable_reason_ = plan_.unreachable;
      outcome_reason_ = planner_->usesGroundTruth()
                            ? "the oracle found no feasible path to the goal on the true terrain"
                            : unreachableReason(plan_, spec_.planner.params, rates_.planner_period);
    } else if (sim().world().steps() >= max_steps) {
      outcome_ = Outcome::timeout;
      outcome_reason_ = "limits.sim_time_s reached";
    }
  }
  joinWorker();
  if (obs_.profile) obs_.profile->steps = sim().world().steps();
  logSample();
  const Outcome outcome = *outcome_;
  event("outcome", {{"outcome", std::string(toString(outcome))}, {"reason", outcome_reason_}});
  if (obs_.frame) obs_.frame(view(), true);

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const engine::Monitor& m = sim().monitor();
  const planner::PlanStats& st = plan_.stats;
  record_.outcome = outcome;
  // on the view the planner judged: the map fenced to the operating area
  const planner::FencedMap fenced(planner_map_, &area_);
  planner_->draw(plan_, record_.overlays, &fenced);
  const bool reached = outcome == Outcome::reached;
  const bool has_oracle = oracle.found && oracle.length_m > 0.0;
  const engine::ElevationMap& map = sensing_.map();
  record_.explored = map.explored();
  record_.explored_cols = map.exploredCols();
  record_.explored_rows = map.exploredRows();
  record_.explored_resolution = spec_.map.resolution;
  record_.explored_origin = map.exploredOrigin();
  record_.result = {
      {"scenario", spec_.name},
      {"seed", spec_.seed},
      {"outcome", toString(outcome)},
      {"outcome_reason", outcome_reason_},
      {"unreachable_reason",
       outcome == Outcome::unreachable ? planner::toString(unreachable_reason_) : "none"},
      {"closest_approach_m", closest_approach_},
      {"sim_time_s", sim().time()},
      {"wall_time_s", wall},
      {"rtf", sim().time() / wall},
      {"path_length_m", path_length_},
      {"max_roll_deg", m.maxAbsRoll() * kRadToDeg},
      {"max_pitch_deg", m.maxAbsPitch() * kRadToDeg},
      {"max_abs_ltr", m.maxAbsLtr()},
      {"subgoals", subgoals_},
      {"tree_nodes_peak", peak_nodes_},
      {"tree_nodes_created", st.tree_nodes_created},
      {"graph_vertices", st.graph_vertices},
      {"graph_edges", st.graph_edges},
      {"hazards", st.hazards},
      {"planner_bytes_peak", peak_bytes_},
      {"planner_tick_ms_p50", quantileAtIndex(tick_ms_, 0.5)},
      {"planner_tick_ms_p99", quantileAtIndex(tick_ms_, 0.99)},
      {"planner", spec_.planner.name},
      {"ground_truth", planner_->usesGroundTruth()},
      {"oracle_found", oracle.found},
      {"oracle_length_m", numberOrNull(oracle.found, oracle.length_m)},
      {"oracle_wall_time_s", oracle_s},
      {"path_ratio", numberOrNull(reached && has_oracle, path_length_ / oracle.length_m)},
      {"spl", numberOrNull(oracle.found, spl(reached, oracle.length_m, path_length_))},
      {"time_to_goal_s", numberOrNull(reached, sim().time())},
      {"tip_overs", outcome == Outcome::tipped ? 1 : 0},
      {"planner_cpu_ms_p50", quantileAtIndex(tick_cpu_ms_, 0.5)},
      {"planner_cpu_ms_p99", quantileAtIndex(tick_cpu_ms_, 0.99)},
      {"explored_fraction", map.exploredFraction()},
      {"goals_reached", goal_index_},
      {"trajectory_hash", traj_hash_.hex()},
      {"final_state_hash",
       [&] {
         Fnv1a h;
         h.value(sim().stateHash());
         return h.hex();
       }()},
      {"log", control_.log},
      {"params", paramsJson(spec_)},
      {"provenance", provenanceJson()},
  };
  return std::move(record_);
}

}  // namespace

RunRecord runScenario(Scenario& scenario, const RunObserver& observer, const LoopRates& rates,
                      const engine::WorldDef& world) {
  engine::pinFloatingPoint();
  Loop loop(scenario, observer, rates, world);
  return loop.run();
}

namespace {

// one trajectory.csv row, newline included
void formatRow(const TrajectorySample& s, char (&line)[256]) {
  std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", s.t, s.x,
                s.y, s.z, s.roll, s.pitch, s.yaw, s.v, s.omega, s.ltr);
}

}  // namespace

std::string trajectoryCsv(const std::vector<TrajectorySample>& trajectory) {
  std::string out = "t,x,y,z,roll,pitch,yaw,v,omega,ltr\n";
  char line[256];
  for (const TrajectorySample& s : trajectory) {
    formatRow(s, line);
    out += line;
  }
  return out;
}

TrajectorySample asWritten(const TrajectorySample& s) {
  char line[256];
  formatRow(s, line);
  TrajectorySample out{};
  char* p = line;
  for (double* f : {&out.t, &out.x, &out.y, &out.z, &out.roll, &out.pitch, &out.yaw, &out.v,
                    &out.omega, &out.ltr}) {
    *f = std::strtod(p, &p);
    if (*p == ',') ++p;
  }
  return out;
}

void writeRunFolder(const RunRecord& record, const ScenarioSpec& spec, const std::string& dir) {
  std::filesystem::create_directories(dir);
  writeFileAtomic(dir + "/trajectory.csv", trajectoryCsv(record.trajectory));
  writeFileAtomic(dir + "/planner.csv", record.planner_csv);
  writeFileAtomic(dir + "/events.jsonl", record.events_jsonl);
  writeFileAtomic(dir + "/scenario.lua", spec.source);
  if (!spec.modules.empty()) std::filesystem::create_directories(dir + "/lib");
  for (const LuaModule& m : spec.modules) writeFileAtomic(dir + "/lib/" + m.name + ".lua", m.text);
}

void writeRunResult(const RunRecord& record, const std::string& dir) {
  writeFileAtomic(dir + "/result.json", record.result.dump(2) + "\n");
}

}  // namespace hapsim::scenarios
