#pragma once
// Rng: the one seeded random source the planner, the LiDAR's noise and the scenarios draw from.
//
// xoshiro256** seeded through splitmix64, with our own mapping to [0, 1), so a seed gives the same
// numbers on every compiler and standard library (std::uniform_real_distribution does not).

#include <cstdint>

namespace hapsim {

class Rng {
 public:
  /// Seeds the four words of state from `seed` through splitmix64.
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  /// Restarts the sequence from `seed`.
  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& word : s_) word = splitmix64(x);
  }

  /// Next 64 random bits.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1): the top 53 bits scaled by 2^-53.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Same state, so the same numbers from here on (a replay checks that a tick drew what the
  /// recorded one drew).
  friend bool operator==(const Rng& a, const Rng& b) {
    for (int i = 0; i < 4; ++i)
      if (a.s_[i] != b.s_[i]) return false;
    return true;
  }
  friend bool operator!=(const Rng& a, const Rng& b) { return !(a == b); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t s_[4];
};

}  // namespace hapsim
