#include "core/stats.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hapsim {
namespace {

// continued fraction for the incomplete beta function (modified Lentz)
double betaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxIterations = 1000;
  constexpr double kEps = 1e-16, kTiny = 1e-300;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEps) break;
  }
  return h;
}

// regularized incomplete beta I_x(a, b)
double incompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double ln =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(ln);
  if (x < (a + 1) / (a + b + 2)) return front * betaContinuedFraction(a, b, x) / a;
  return 1 - front * betaContinuedFraction(b, a, 1 - x) / b;
}

// x with I_x(a, b) = q, by bisection (monotone in x)
double betaQuantile(double q, double a, double b) {
  constexpr int kBisections = 200;
  double lo = 0, hi = 1;
  for (int i = 0; i < kBisections && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (incompleteBeta(a, b, mid) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double quantileAtIndex(std::vector<double> v, double q, double if_empty) {
  if (v.empty()) return if_empty;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

double quantileNearestRank(std::vector<double> v, double q, double if_empty) {
  if (v.empty()) return if_empty;
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

double medianMidpoint(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double weightedQuantile(const std::vector<std::pair<double, double>>& sorted_value_weight,
                        double total, double q) {
  double acc = 0;
  for (const auto& [value, weight] : sorted_value_weight) {
    acc += weight;
    if (acc >= q * total) return value;
  }
  return sorted_value_weight.empty() ? 0.0 : sorted_value_weight.back().first;
}

std::pair<double, double> clopperPearson(long k, long n, double confidence) {
  if (n <= 0) return {0.0, 1.0};
  const double a = 1 - confidence;
  const double lo =
      k == 0 ? 0.0 : betaQuantile(a / 2, static_cast<double>(k), static_cast<double>(n - k + 1));
  const double hi =
      k == n ? 1.0
             : betaQuantile(1 - a / 2, static_cast<double>(k + 1), static_cast<double>(n - k));
  return {lo, hi};
}

double clopperPearsonUpper(long k, long n, double confidence) {
  if (n <= 0) return 1.0;
  if (k == 0) return 1 - std::pow(1 - confidence, 1.0 / static_cast<double>(n));
  if (k >= n) return 1.0;
  return betaQuantile(confidence, static_cast<double>(k + 1), static_cast<double>(n - k));
}

std::pair<double, double> wilsonInterval(int k, int n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace hapsim
