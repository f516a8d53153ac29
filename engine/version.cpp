#include "engine/version.h"

#include <LinearMath/btScalar.h>
#include <assimp/version.h>

namespace hapsim {

std::string versionString() {
  const int bt = btGetVersion();
  return "hapsim 0.1.0 (Bullet " + std::to_string(bt / 100) + "." + std::to_string(bt % 100) +
         ", assimp " + std::to_string(aiGetVersionMajor()) + "." +
         std::to_string(aiGetVersionMinor()) + "." + std::to_string(aiGetVersionPatch()) + ")";
}

}  // namespace hapsim
