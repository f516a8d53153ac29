#include "scenarios/validation/stats.h"

#include "core/stats.h"

namespace hapsim::scenarios {

CellCounts countCell(const std::vector<const EdgeTrial*>& trials, size_t bit, bool sensed) {
  CellCounts c;
  for (Outcome o : kDriveFailures) c.failures_by_outcome[toString(o)] = 0;
  for (const EdgeTrial* t : trials) {
    const std::string& bits = sensed ? t->accept_sensed : t->accept_true;
    const bool acc = bit < bits.size() && bits[bit] == '1';
    const Outcome o = t->outcome();
    if (acc) {
      ++c.accepted;
      if (o != Outcome::traversed) ++c.failures, ++c.failures_by_outcome[toString(o)];
    } else if (o == Outcome::traversed) {
      ++c.rejected_traversable;
    }
  }
  return c;
}

nlohmann::json ratio(long k, long n) {
  if (n <= 0) return nullptr;
  return static_cast<double>(k) / static_cast<double>(n);
}

nlohmann::json rateJson(long k, long n, double confidence) {
  const auto [lo, hi] = clopperPearson(k, n, confidence);
  return {{"rate", ratio(k, n)}, {"ci", {lo, hi}}};
}

}  // namespace hapsim::scenarios
