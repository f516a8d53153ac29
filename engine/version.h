#pragma once
// Versions of hapsim and of the libraries it runs with, for --version and result files: what a
// reproduction of a run needs (docs/determinism.md).

#include <string>
#include <utility>
#include <vector>

namespace hapsim {

/// (key, value) in a fixed order: hapsim, commit (at configure time, "-dirty" with local
/// changes), bullet, embree, embree_isa, assimp, gdal, glibc, libm (where sin, exp, ... come
/// from), cpu (the model name).
std::vector<std::pair<std::string, std::string>> provenance();

/// "hapsim 0.1.0 (commit ...; Bullet 3.24, Embree 3.13.5 (ISA sse2), ...)" from provenance().
std::string versionString();

}  // namespace hapsim
