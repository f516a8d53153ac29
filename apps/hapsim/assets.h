#pragma once
// Where the CLI finds shipped assets: $HAPSIM_ASSETS, else the source tree's assets/ folder.

#include <string>

namespace hapsim::cli {

/// Path of a shipped asset, e.g. assetPath("terrain/hills.ply").
std::string assetPath(const std::string& relative);

}  // namespace hapsim::cli
