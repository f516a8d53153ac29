#include "engine/hash.h"

#include <gtest/gtest.h>

TEST(Fnv1a, KnownVectorAndOrderSensitivity) {
  hapsim::Fnv1a h;
  h.bytes("a", 1);
  EXPECT_EQ(h.digest(), 0xaf63dc4c8601ec8cull);  // FNV-1a 64 of "a"
  hapsim::Fnv1a x, y;
  x.value(1.0);
  x.value(2.0);
  y.value(2.0);
  y.value(1.0);
  EXPECT_NE(x.digest(), y.digest());
}
