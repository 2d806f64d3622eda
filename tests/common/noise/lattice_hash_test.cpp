#include "common/noise/lattice_hash.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/noise/prng.h"

namespace cave {
namespace {

TEST(LatticeHashTest, IsAPermutationStoredTwice) {
  for (uint64_t seed : {0ull, 1ull, 12345ull, ~0ull}) {
    const LatticeHash hash(seed);
    std::vector<int> count(LatticeHash::kSize, 0);
    for (int i = 0; i < LatticeHash::kSize; ++i) {
      ASSERT_GE(hash[i], 0);
      ASSERT_LT(hash[i], LatticeHash::kSize);
      ++count[hash[i]];
      EXPECT_EQ(hash[i + LatticeHash::kSize], hash[i]);
    }
    for (int c : count) EXPECT_EQ(c, 1);
  }
}

TEST(LatticeHashTest, SameSeedSameTableOtherSeedOtherTable) {
  const LatticeHash a(1);
  const LatticeHash b(1);
  const LatticeHash c(2);
  int same_as_c = 0;
  int fixed_points = 0;
  for (int i = 0; i < LatticeHash::kSize; ++i) {
    EXPECT_EQ(a[i], b[i]);
    same_as_c += a[i] == c[i];
    fixed_points += a[i] == i;
  }
  // A random permutation agrees with another (or the identity) in ~1 place.
  EXPECT_LT(same_as_c, 8);
  EXPECT_LT(fixed_points, 8);
}

TEST(FloorToInt64Test, MatchesStdFloor) {
  // Signed zeros, tiny and half-integer values, both sides of 0, near 2^52 (last
  // fractional bit) and large.
  const double cases[] = {0.0,         -0.0,         0.5,           -0.5,     1.0,    -1.0,
                          -1e-300,     1e-300,       255.999,       -255.999, -256.0, 1e15 + 0.5,
                          -1e15 - 0.5, 0x1p52 - 0.5, -0x1p52 + 0.5, 0x1p61,   -0x1p61};
  for (double v : cases) EXPECT_EQ(FloorToInt64(v), static_cast<int64_t>(std::floor(v))) << v;
  Prng rng(9);
  for (int i = 0; i < 100000; ++i) {
    const double v = (rng.Uniform01() * 2 - 1) * std::ldexp(1.0, static_cast<int>(rng.Below(60)));
    ASSERT_EQ(FloorToInt64(v), static_cast<int64_t>(std::floor(v))) << v;
  }
}

}  // namespace
}  // namespace cave
