#pragma once
// Versions of hapsim and of the libraries it was built against, for --version and result files.

#include <string>

namespace hapsim {

/// "hapsim 0.1.0 (Bullet 3.24, assimp 5.2.x)".
std::string versionString();

}  // namespace hapsim
