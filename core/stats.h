#pragma once
// Order statistics and binomial intervals. The quantiles differ in definition on purpose: each
// keeps the numbers its reports have always printed.

#include <utility>
#include <vector>

namespace hapsim {

/// Element floor(q * n) of the sorted values (the largest for q >= 1); `if_empty` for none.
/// For q = 0.5 the upper median v[n / 2].
double quantileAtIndex(std::vector<double> v, double q, double if_empty = 0.0);

/// Nearest rank: the ceil(q * n)-th smallest value (the largest past the end); `if_empty` for none.
double quantileNearestRank(std::vector<double> v, double q, double if_empty = 0.0);

/// The middle value, or the mean of the two middle ones for an even count; NaN for none.
double medianMidpoint(std::vector<double> v);

/// Weighted quantile q in [0, 1] of (value, weight) pairs sorted by value, `total` the weights'
/// sum: the first value whose running weight reaches q * total.
double weightedQuantile(const std::vector<std::pair<double, double>>& sorted_value_weight,
                        double total, double q);

/// Exact (Clopper-Pearson) two-sided interval for k successes in n at `confidence`; n = 0 gives
/// [0, 1].
std::pair<double, double> clopperPearson(long k, long n, double confidence);
/// Exact one-sided upper bound for k in n at `confidence`.
double clopperPearsonUpper(long k, long n, double confidence);

/// Wilson score interval of k successes in n at the two-sided normal quantile z; n = 0 gives
/// [0, 1].
std::pair<double, double> wilsonInterval(int k, int n, double z);

}  // namespace hapsim
