// The seeded Rng: bit-exact from a seed, uniform in [0, 1).
#include "core/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

namespace hapsim {
namespace {

TEST(Rng, SeededBitExactAndUniform) {
  Rng a(42), b(42), c(43);
  const std::uint64_t first = a.next();
  EXPECT_EQ(first, b.next());
  EXPECT_NE(first, c.next());
  // a fixed value pins the generator across compilers and standard libraries
  Rng fixed(1);
  EXPECT_EQ(fixed.next(), 0xb3f2af6d0fc710c5ULL);
  double sum = 0.0, lo = 1.0, hi = 0.0;
  Rng u(7);
  for (int i = 0; i < 100000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x, lo = std::min(lo, x), hi = std::max(hi, x);
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
  EXPECT_LT(lo, 0.001);
  EXPECT_GT(hi, 0.999);
}

}  // namespace
}  // namespace hapsim
