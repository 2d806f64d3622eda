#include "common/distribution/bias_batch.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/distribution/bias.h"
#include "common/noise/noise_batch.h"
#include "common/noise/prng.h"

namespace cave {
namespace {

// The thesis's bias parameters (bias_test.cpp) and a few more.
constexpr double kParams[] = {0.0005, 0.005, 0.05, 0.2, 0.5, 0.8, 0.95, 0.9995};

struct Pairs {
  std::vector<double> t, noise;
  void Add(double tv, double nv) {
    t.push_back(tv);
    noise.push_back(nv);
  }
};

// Random t (uniform and log-uniform down to subnormals) against uniform noise, and the
// hard cases: the noise exactly at the power, one ulp either side of it, t at 0 and 1,
// noise at 0 and 1. The count is odd, so every target has a tail too.
Pairs TestPairs(double exponent, int random) {
  Pairs p;
  Prng prng(static_cast<uint64_t>(exponent * 1e6) + 3);
  for (int i = 0; i < random; ++i) {
    const double t = i % 2 == 0 ? prng.Uniform01() : std::exp2(-1070.0 * prng.Uniform01());
    p.Add(t, prng.Uniform01());
    const double power = BiasWith(t, exponent);
    p.Add(t, power);
    p.Add(t, std::nextafter(power, 2.0));
    p.Add(t, std::nextafter(power, -1.0));
  }
  for (double t : {0.0, 1.0, 0x1p-1074, 0.5, std::nextafter(1.0, 0.0)})
    for (double n : {0.0, 1.0, 0.5, 0x1p-1074}) p.Add(t, n);
  p.Add(0.25, 0.0);
  return p;
}

std::vector<uint8_t> ScalarDecisions(const Pairs& p, double exponent) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i < p.t.size(); ++i) out.push_back(BiasWith(p.t[i], exponent) > p.noise[i]);
  return out;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandom = 1 << 12;
#else
constexpr int kRandom = 1 << 16;  // 2^18 pairs per bias parameter and target
#endif

struct TargetGuard {
  ~TargetGuard() { ForceNoiseBatchTargetForTest(""); }
};

// Every decision is the scalar one on every target the machine runs, including the
// pairs one ulp from a tie, where an approximation alone would decide some wrongly (a
// kernel with no margin fails here).
TEST(BiasBatchTest, DecisionsAreTheScalarOnesOnEveryTarget) {
  const TargetGuard guard;
  const std::vector<std::string> targets = NoiseBatchTargets();
  ASSERT_FALSE(targets.empty());
  for (double b : kParams) {
    const double exponent = BiasExponent(b);
    const Pairs pairs = TestPairs(exponent, kRandom);
    const std::vector<uint8_t> expected = ScalarDecisions(pairs, exponent);
    size_t above = 0;
    for (uint8_t e : expected) above += e;
    EXPECT_GT(above, pairs.t.size() / 8) << b;
    EXPECT_LT(above, pairs.t.size() - pairs.t.size() / 8) << b;
    for (const std::string& target : targets) {
      ASSERT_TRUE(ForceNoiseBatchTargetForTest(target));
      std::vector<uint8_t> actual(pairs.t.size(), 7);
      BiasAboveBatch(pairs.t.data(), pairs.noise.data(), pairs.t.size(), exponent, actual.data());
      size_t differences = 0;
      for (size_t i = 0; i < actual.size(); ++i) differences += actual[i] != expected[i];
      EXPECT_EQ(differences, 0u) << target << " b " << b;
    }
  }
}

// Any count, from none to a few vectors and a tail.
TEST(BiasBatchTest, AnyCount) {
  const double exponent = BiasExponent(0.05);
  const Pairs pairs = TestPairs(exponent, 40);
  const std::vector<uint8_t> expected = ScalarDecisions(pairs, exponent);
  for (size_t n = 0; n <= 37; ++n) {
    std::vector<uint8_t> actual(n + 1, 7);
    BiasAboveBatch(pairs.t.data(), pairs.noise.data(), n, exponent, actual.data());
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(actual[i], expected[i]) << n << " " << i;
    EXPECT_EQ(actual[n], 7) << "wrote past n = " << n;
  }
}

}  // namespace
}  // namespace cave
