// hapsim report DIR… [--out DIR]: (re)builds report.html in each run folder; with several folders
// (or --out) also a comparison report: HAP vs Full Tree memory/node curves (mean ± sd), a success
// table and a grid of the final pictures.

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/hapsim/commands.h"
#include "apps/hapsim/render_run.h"
#include "core/input_error.h"
#include "render/report.h"
#include "render/run_folder.h"

namespace hapsim::cli {
namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::vector<std::string> dirs;
  std::string out;  // comparison folder; default: <common parent>/report
  bool json = false;
  bool quiet = false;
};

// the deepest folder that holds every run folder, or "." when they share none
std::string commonParent(const std::vector<std::string>& dirs) {
  fs::path common = fs::absolute(dirs[0]).lexically_normal().parent_path();
  for (const auto& d : dirs) {
    const fs::path p = fs::absolute(d).lexically_normal().parent_path();
    fs::path shared;
    for (auto a = common.begin(), b = p.begin(); a != common.end() && b != p.end() && *a == *b;
         ++a, ++b)
      shared /= *a;
    common = shared;
  }
  return common.empty() || common == common.root_path() ? "." : fs::relative(common).string();
}

int runReport(const ReportOptions& o) {
  nlohmann::json out = {{"reports", nlohmann::json::array()},
                        {"gnuplot", render::gnuplotAvailable()}};
  try {
    for (const auto& d : o.dirs) {
      const render::RunFolder run = render::loadRunFolder(d);
      const std::string path = render::writeRunReport(d, reportLimits(run.result));
      out["reports"].push_back(path);
      if (!o.quiet && !o.json) std::cout << "wrote " << path << "\n";
    }
    if (o.dirs.size() > 1 || !o.out.empty()) {
      const std::string dir = o.out.empty() ? commonParent(o.dirs) + "/report" : o.out;
      const std::string path = render::writeComparisonReport(o.dirs, dir);
      out["comparison"] = path;
      if (!o.quiet && !o.json) std::cout << "wrote " << path << " (" << o.dirs.size() << " runs)\n";
    }
  } catch (const render::RunFolderError& e) {
    throw InputError(e.what());
  }
  if (!render::gnuplotAvailable() && !o.json)
    std::cerr << "report: the gnuplot program is not installed (apt-get install gnuplot-nox); the "
                 "reports have no plots\n";
  if (o.json) std::cout << out.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void addReportCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = parent.add_subcommand(
      "report",
      "Build or rebuild report.html in run folders; with several, also a comparison report");
  cmd->add_option("dirs", o->dirs, "Run folders (each with result.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Comparison report folder (default: <common parent>/report)");
  cmd->add_flag("--json", o->json, "Print the written paths as JSON");
  cmd->add_flag("--quiet", o->quiet, "Print nothing on success");
  cmd->callback([o, &run] { run = [o] { return runReport(*o); }; });
}

}  // namespace hapsim::cli
