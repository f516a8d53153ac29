#include "apps/hapsim/assets.h"

#include <cstdlib>

namespace hapsim::cli {

std::string assetPath(const std::string& relative) {
  const char* env = std::getenv("HAPSIM_ASSETS");
  const std::string root = env && *env ? env : HAPSIM_DEFAULT_ASSET_DIR;
  return root + "/" + relative;
}

std::string scenarioPath(const std::string& relative) {
  const char* env = std::getenv("HAPSIM_SCENARIOS");
  const std::string root = env && *env ? env : HAPSIM_DEFAULT_SCENARIO_DIR;
  return root + "/" + relative;
}

}  // namespace hapsim::cli
