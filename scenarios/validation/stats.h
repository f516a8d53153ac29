#pragma once
// The validation's rates: per grid cell and map, what the check accepted and how those edges
// drove, and each rate with its exact binomial interval (core/stats.h's Clopper-Pearson).

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenarios/validation/trial.h"

namespace hapsim::scenarios {

/// One grid cell's decisions on one map (sensed or true) against one vehicle's drives.
struct CellCounts {
  long accepted = 0;                                // edges the check accepted
  long failures = 0;                                // accepted edges that failed at some speed
  long rejected_traversable = 0;                    // rejected edges that every speed traversed
  std::map<std::string, long> failures_by_outcome;  // failures by their name, every kind listed
};

/// Counts grid cell `bit` (α-major, as EdgeTrial::accept_sensed) on the sensed map or the true one.
CellCounts countCell(const std::vector<const EdgeTrial*>& trials, size_t bit, bool sensed);

/// k / n, or null when n = 0.
nlohmann::json ratio(long k, long n);

/// {"rate": k / n (null when n = 0), "ci": [lo, hi]}, the two-sided Clopper-Pearson interval at
/// `confidence`.
nlohmann::json rateJson(long k, long n, double confidence);

}  // namespace hapsim::scenarios
