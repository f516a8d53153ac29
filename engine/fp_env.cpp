#include "engine/fp_env.h"

#include <cfenv>
#include <stdexcept>

namespace hapsim::engine {

void pinFloatingPoint() {
  if (std::fesetenv(FE_DFL_ENV) != 0) throw std::runtime_error("fesetenv(FE_DFL_ENV) failed");
}

}  // namespace hapsim::engine
