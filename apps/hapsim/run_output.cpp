#include "apps/hapsim/run_output.h"

#include <unistd.h>

#include <cstdio>
#include <memory>

#include "core/input_error.h"
#include "planner/registry.h"
#include "scenarios/output_folder.h"
#include "scenarios/runner.h"

namespace hapsim::cli {

namespace {

constexpr double kTtyProgressEvery = 0.5;     // sim s between updates of the progress line
constexpr double kPlainProgressEvery = 10.0;  // sim s between plain progress lines

const char* statusName(planner::PlanStatus s) {
  switch (s) {
    case planner::PlanStatus::navigating:
      return "navigating";
    case planner::PlanStatus::reached:
      return "reached";
    case planner::PlanStatus::no_frontier:
      return "no_frontier";
    case planner::PlanStatus::unreachable:
      return "unreachable";
  }
  return "?";
}

}  // namespace

// The scenario's `render` table where the command line left a flag at its default.
RenderRunOptions withScenarioRender(RenderRunOptions o, const scenarios::RenderSpec& r) {
  const RenderRunOptions defaults;
  if (!(o.frames_every > 0)) o.frames_every = r.every_s;
  o.video = o.video || r.video;
  if (o.layers == defaults.layers && !r.layers.empty()) {
    o.layers.clear();
    for (const std::string& l : r.layers) {
      if (!o.layers.empty()) o.layers += ",";
      o.layers += l;
    }
  }
  if (o.size == defaults.size && r.width == r.height) o.size = r.width;
  return o;
}

int runAndWrite(scenarios::Scenario& sc, const RunOutputOptions& opts) {
  RunOutputOptions o = opts;
  o.render = withScenarioRender(opts.render, sc.spec.render);
  scenarios::RunObserver obs;
  const bool tty = isatty(STDERR_FILENO);
  if (!o.quiet) {
    obs.progress_every_s = tty ? kTtyProgressEvery : kPlainProgressEvery;
    obs.progress = [tty](const scenarios::RunView& v) {
      const auto& s = v.sim.monitor().last();
      const double dist = (s.position.head<2>() - v.goal).norm();
      std::fprintf(stderr, "%s[%s] t %6.1f s  to goal %5.1f m  tree %4zu  hazards %3zu  %s%s",
                   tty ? "\r" : "", v.spec.name.c_str(), s.t, dist, v.plan.stats.tree_nodes,
                   v.plan.stats.hazards, statusName(v.plan.status), tty ? "   " : "\n");
      std::fflush(stderr);
    };
  }
  RunFolderWriter folder(o.out_dir, o.force);
  RunPicture picture = runPicture(sc);
  // frames are drawn during the run, from the planner's live state
  const std::unique_ptr<render::FrameRenderer> frames =
      attachFrames(obs, o.out_dir, picture, sc.spec.name, o.render);
  const scenarios::RunRecord rec = scenarios::runScenario(sc, obs);
  if (!o.quiet && tty) std::fprintf(stderr, "\n");
  if (sc.lua) sc.spec.modules = sc.lua->modules();  // callbacks may have required more
  scenarios::writeRunFolder(rec, sc.spec, o.out_dir);
  picture.frames = frames.get();
  const int render_rc = renderRun(o.out_dir, picture, rec, o.render, o.quiet);
  scenarios::writeRunResult(rec, o.out_dir);  // the commit point
  folder.commit();
  if (render_rc) return render_rc;
  if (!o.quiet) {
    const auto& r = rec.result;
    std::printf(
        "%s: %s after %.1f s sim (%.1f s wall, %.1fx real time), %.1f m, %d subgoals, max roll "
        "%.1f deg, "
        "max pitch %.1f deg -> %s/\n",
        sc.spec.name.c_str(), toString(rec.outcome), r["sim_time_s"].get<double>(),
        r["wall_time_s"].get<double>(), r["rtf"].get<double>(), r["path_length_m"].get<double>(),
        r["subgoals"].get<int>(), r["max_roll_deg"].get<double>(), r["max_pitch_deg"].get<double>(),
        o.out_dir.c_str());
  }
  return rec.exitCode();
}

std::vector<scenarios::Override> commandLineOverrides(const std::vector<std::string>& sets,
                                                      const std::string& planner) {
  std::vector<scenarios::Override> overrides;
  for (const std::string& s : sets) overrides.push_back(scenarios::parseOverride(s));
  if (!planner.empty()) {
    if (!planner::findPlanner(planner))
      throw InputError("--planner " + planner + ": expected one of " + planner::plannerNames());
    overrides.push_back({"planner.name", planner});
  }
  return overrides;
}

}  // namespace hapsim::cli
