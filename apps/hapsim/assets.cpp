#include "apps/hapsim/assets.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace hapsim::cli {
namespace {

// `sub` of the data folder beside the running executable (HAPSIM_DATA_FROM_BIN, relative to
// bin/), or "" when there is none: a binary run from its build tree has no such folder
std::string installedRoot(const char* sub) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const std::filesystem::path dir =
      (exe.parent_path() / HAPSIM_DATA_FROM_BIN / sub).lexically_normal();
  return std::filesystem::is_directory(dir, ec) ? dir.string() : "";
}

std::string dataRoot(const char* env_name, const char* sub, const char* source_dir) {
  if (const char* env = std::getenv(env_name); env && *env) return env;
  if (std::string installed = installedRoot(sub); !installed.empty()) return installed;
  return source_dir;
}

}  // namespace

std::string assetPath(const std::string& relative) {
  return dataRoot("HAPSIM_ASSETS", "assets", HAPSIM_DEFAULT_ASSET_DIR) + "/" + relative;
}

std::string scenarioPath(const std::string& relative) {
  return dataRoot("HAPSIM_SCENARIOS", "scenarios", HAPSIM_DEFAULT_SCENARIO_DIR) + "/" + relative;
}

}  // namespace hapsim::cli
