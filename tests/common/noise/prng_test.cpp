#include "common/noise/prng.h"

#include <bit>
#include <cstdint>
#include <set>

#include <gtest/gtest.h>

namespace cave {
namespace {

// The first outputs of SplitMix64-seeded xoshiro256**, cross-checked against an
// independent transcription of the reference algorithms (Python, arbitrary precision
// integers masked to 64 bits) when these values were recorded.
TEST(PrngTest, GoldenOutputsSeed1) {
  Prng rng(1);
  EXPECT_EQ(rng.Next(), 12966619160104079557u);
  EXPECT_EQ(rng.Next(), 9600361134598540522u);
  EXPECT_EQ(rng.Next(), 10590380919521690900u);
  EXPECT_EQ(rng.Next(), 7218738570589545383u);
  EXPECT_EQ(rng.Below(1000), 697u);
  EXPECT_EQ(rng.Below(1000), 143u);
  EXPECT_EQ(rng.Below(1000), 71u);
  EXPECT_EQ(rng.Below(1000), 381u);
  EXPECT_EQ(rng.Uniform01(), 0.86715248476860041);
  EXPECT_EQ(rng.Uniform01(), 0.55170986341058526);
}

TEST(PrngTest, GoldenOutputsSeed12345) {
  Prng rng(12345);
  EXPECT_EQ(rng.Next(), 13720838825685603483u);
  EXPECT_EQ(rng.Next(), 2398916695208396998u);
  EXPECT_EQ(rng.Next(), 17770384849984869256u);
  EXPECT_EQ(rng.Next(), 891717726879801395u);
  EXPECT_EQ(rng.Below(1000), 555u);
  EXPECT_EQ(rng.Below(1000), 10u);
  EXPECT_EQ(rng.Below(1000), 159u);
  EXPECT_EQ(rng.Below(1000), 295u);
  EXPECT_EQ(rng.Uniform01(), 0.38596574267734496);
  EXPECT_EQ(rng.Uniform01(), 0.91061307555070869);
}

TEST(PrngTest, SameSeedSameSequenceNearbySeedsUnrelated) {
  Prng a(42);
  Prng b(42);
  Prng c(43);
  int equal_to_neighbour = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t va = a.Next();
    ASSERT_EQ(va, b.Next());
    equal_to_neighbour += va == c.Next();
  }
  EXPECT_EQ(equal_to_neighbour, 0);
}

TEST(PrngTest, BelowStaysInRange) {
  Prng rng(7);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(rng.Below(1), 0u);
  for (uint64_t n : {2ull, 3ull, 10ull, 255ull, 256ull, 1000003ull, (1ull << 63) + 1}) {
    for (int i = 0; i < 2000; ++i) ASSERT_LT(rng.Below(n), n);
  }
}

// Fraction of draws below 2^63 from a generator of values in [0, 3 * 2^62).
template <typename Draw>
double FractionOfLowerHalf(Draw draw) {
  constexpr int kDraws = 200000;
  int low = 0;
  for (int i = 0; i < kDraws; ++i) low += draw() < (1ull << 63);
  return static_cast<double>(low) / kDraws;
}

// n = 3 * 2^62 makes modulo bias large: x % n maps [0, 2^62) twice, so a biased
// generator puts 3/4 of its draws below 2^63 instead of the uniform 2/3.
TEST(PrngTest, BelowIsFreeOfModuloBias) {
  constexpr uint64_t n = 3ull << 62;
  Prng rng(11);
  const double fraction = FractionOfLowerHalf([&] { return rng.Below(n); });
  EXPECT_NEAR(fraction, 2.0 / 3.0, 0.005);  // ~5 standard deviations
}

TEST(PrngTest, BiasCheckCatchesNaiveModulo) {
  constexpr uint64_t n = 3ull << 62;
  Prng rng(11);
  const double fraction = FractionOfLowerHalf([&] { return rng.Next() % n; });
  EXPECT_GT(std::abs(fraction - 2.0 / 3.0), 0.05);
}

TEST(PrngTest, BelowIsUniformOverSmallRange) {
  Prng rng(5);
  constexpr int kBuckets = 10;
  constexpr int kDraws = 100000;
  int counts[kBuckets] = {};
  for (int i = 0; i < kDraws; ++i) ++counts[rng.Below(kBuckets)];
  double chi2 = 0;
  for (int c : counts) {
    const double expected = static_cast<double>(kDraws) / kBuckets;
    chi2 += (c - expected) * (c - expected) / expected;
  }
  EXPECT_LT(chi2, 27.88);  // chi-square, 9 degrees of freedom, p = 0.001
}

TEST(PrngTest, Uniform01IsInUnitIntervalOn53BitGrid) {
  Prng rng(3);
  double sum = 0;
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double scaled = u * 0x1.0p53;
    ASSERT_EQ(scaled, static_cast<double>(static_cast<uint64_t>(scaled)));
    sum += u;
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.005);
}

TEST(HashCombineTest, GoldenAndDeterministic) {
  EXPECT_EQ(HashCombine(1, 7), 12966676493058619558u);
  EXPECT_EQ(HashCombine(12345, 7), 92731124470964410u);
  EXPECT_EQ(HashCombine(99, 100), HashCombine(99, 100));
}

TEST(HashCombineTest, OrderMattersAndSaltsNeverCollide) {
  EXPECT_NE(HashCombine(1, 2), HashCombine(2, 1));
  std::set<uint64_t> seen;
  for (uint64_t salt = 0; salt < 10000; ++salt) seen.insert(HashCombine(12345, salt));
  EXPECT_EQ(seen.size(), 10000u);
}

// Flipping one input bit flips about half of the output bits (avalanche), so sub-seeds
// of consecutive indices are unrelated.
TEST(HashCombineTest, Avalanche) {
  long total = 0;
  int trials = 0;
  for (uint64_t b = 0; b < 64; ++b) {
    for (int bit = 0; bit < 64; ++bit) {
      total += std::popcount(HashCombine(77, b) ^ HashCombine(77, b ^ (1ull << bit)));
      total += std::popcount(HashCombine(b, 77) ^ HashCombine(b ^ (1ull << bit), 77));
      trials += 2;
    }
  }
  EXPECT_NEAR(static_cast<double>(total) / trials, 32.0, 0.5);
}

}  // namespace
}  // namespace cave
