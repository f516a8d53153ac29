#include "engine/version.h"

#include <LinearMath/btScalar.h>
#include <assimp/version.h>
#include <gdal.h>
#include <gnu/libc-version.h>

#include <fstream>

#include "engine/portable_libm.h"
#include "engine/ray_caster.h"

#ifndef HAPSIM_COMMIT
#define HAPSIM_COMMIT "unknown"
#endif

namespace hapsim {
namespace {

// the first "model name" line of /proc/cpuinfo, "unknown" without one
std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos && colon + 2 <= line.size()) return line.substr(colon + 2);
    }
  return "unknown";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> provenance() {
  const int bt = btGetVersion();
  return {
      {"hapsim", "0.1.0"},
      {"commit", HAPSIM_COMMIT},
      {"bullet", std::to_string(bt / 100) + "." + std::to_string(bt % 100)},
      {"embree", engine::embreeVersion()},
      {"embree_isa", engine::embreeIsa()},
      {"assimp", std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) +
                     "." + std::to_string(aiGetVersionPatch())},
      {"gdal", GDALVersionInfo("RELEASE_NAME")},
      {"glibc", gnu_get_libc_version()},
      {"libm", hapsim_portable_libm()},
      {"cpu", cpuModel()},
  };
}

std::string versionString() {
  const auto p = provenance();
  const auto at = [&](const char* key) {
    for (const auto& [k, v] : p)
      if (k == key) return v;
    return std::string();
  };
  return "hapsim " + at("hapsim") + " (commit " + at("commit") + "; Bullet " + at("bullet") +
         ", Embree " + at("embree") + " ISA " + at("embree_isa") + ", assimp " + at("assimp") +
         ", GDAL " + at("gdal") + ", glibc " + at("glibc") + ", libm " + at("libm") + "; CPU " +
         at("cpu") + ")";
}

}  // namespace hapsim
