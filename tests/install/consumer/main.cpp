// Calls into the engine through an installed hapsim: prints its provenance line.
#include <cstdio>

#include "engine/version.h"
#include "scenarios/scenario.h"

int main() {
  std::printf("%s\n", hapsim::versionString().c_str());
  return 0;
}
