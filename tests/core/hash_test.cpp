#include "core/hash.h"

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

// the renderer's cache keys: one 8-byte word, then 3 tail bytes, from the (short) default seed
TEST(Fnv1aWords, KnownValueDiffersFromByteWise) {
  EXPECT_EQ(hapsim::fnv1aWords("hapsim-core", 11), 0x84f4dd4fe9f7bbc7ull);
  EXPECT_EQ(hapsim::fnv1aWords("a", 1), 0x44bd8ad473cd9906ull);
  hapsim::Fnv1a h;
  h.bytes("hapsim-core", 11);
  EXPECT_NE(h.digest(), hapsim::fnv1aWords("hapsim-core", 11, 0xcbf29ce484222325ull));
}
