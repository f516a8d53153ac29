#pragma once
// Where the CLI finds shipped assets and scenario scripts: an environment variable, else the
// share/hapsim folder of the installation the running binary belongs to, else the source tree it
// was built from.

#include <string>

namespace hapsim::cli {

/// Path of a shipped asset, e.g. assetPath("terrain/hills.ply"): under $HAPSIM_ASSETS, else
/// <bin>/../share/hapsim/assets when installed, else the source tree's assets/ folder.
std::string assetPath(const std::string& relative);
/// Path of a shipped scenario script, e.g. scenarioPath("demo.lua"): under $HAPSIM_SCENARIOS,
/// else <bin>/../share/hapsim/scenarios when installed, else the source tree's scenarios/ folder.
std::string scenarioPath(const std::string& relative);

}  // namespace hapsim::cli
