#pragma once
// Where the CLI finds shipped assets and scenario scripts (environment overrides, else the
// source tree).

#include <string>

namespace hapsim::cli {

/// Path of a shipped asset, e.g. assetPath("terrain/hills.ply").
std::string assetPath(const std::string& relative);
/// Path of a shipped scenario script, e.g. scenarioPath("demo.lua"): $HAPSIM_SCENARIOS, else the
/// source tree's scenarios/ folder.
std::string scenarioPath(const std::string& relative);

}  // namespace hapsim::cli
