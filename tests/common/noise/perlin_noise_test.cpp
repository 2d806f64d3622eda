#include "common/noise/perlin_noise.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/common/noise/noise_test_util.h"

namespace cave {
namespace {

using testing::kGoldenPoints;

double SampleAt(const PerlinNoise& noise, const glm::dvec3& p) {
  return noise.Sample(p.x, p.y, p.z);
}

// Recorded once with printf("%.17g") from this implementation; EXPECT_EQ compares bits.
constexpr double kGoldenSeed1[8] = {
    -0.12994923442602158, -0.2230139747262001, -0.46585314856750082, -0.1213296566412371,
    -0.40691344651159456, 0.59332548887395409, 0.19321061887997329,  -0.00499991808865838};
constexpr double kGoldenSeed12345[8] = {
    0.19441994279623032,  0.50287271291017532, -0.02508192644375035, -0.40290838500752396,
    -0.02110707612992491, 0.33127093324933071, 0.20599200000000173,  0.0029999196822616254};

TEST(PerlinNoiseTest, GoldenValues) {
  const PerlinNoise seed1(1);
  const PerlinNoise seed12345(12345);
  for (size_t i = 0; i < kGoldenPoints.size(); ++i) {
    EXPECT_EQ(SampleAt(seed1, kGoldenPoints[i]), kGoldenSeed1[i]) << "point " << i;
    EXPECT_EQ(SampleAt(seed12345, kGoldenPoints[i]), kGoldenSeed12345[i]) << "point " << i;
  }
}

// The golden comparison has teeth: a neighbouring seed misses (nearly) every value.
TEST(PerlinNoiseTest, GoldenValuesCatchAChangedSeed) {
  const PerlinNoise seed2(2);
  int matches = 0;
  for (size_t i = 0; i < kGoldenPoints.size(); ++i) {
    matches += SampleAt(seed2, kGoldenPoints[i]) == kGoldenSeed1[i];
  }
  EXPECT_EQ(matches, 0);
}

// Ken Perlin's reference ImprovedNoise.noise (2002) on our table, transcribed with his
// grad() bit tests and std::floor; ours must agree wherever it does not clamp.
double ReferencePerlin(const LatticeHash& p, double x, double y, double z) {
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  auto lerp = [](double t, double a, double b) { return a + t * (b - a); };
  auto grad = [](int hash, double gx, double gy, double gz) {
    const int h = hash & 15;
    const double u = h < 8 ? gx : gy;
    const double v = h < 4 ? gy : h == 12 || h == 14 ? gx : gz;
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
  };
  const int X = static_cast<int>(static_cast<int64_t>(std::floor(x)) & 255);
  const int Y = static_cast<int>(static_cast<int64_t>(std::floor(y)) & 255);
  const int Z = static_cast<int>(static_cast<int64_t>(std::floor(z)) & 255);
  x -= std::floor(x);
  y -= std::floor(y);
  z -= std::floor(z);
  const double u = fade(x), v = fade(y), w = fade(z);
  const int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
  const int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
  return lerp(
      w,
      lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
           lerp(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
      lerp(v, lerp(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
           lerp(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
}

TEST(PerlinNoiseTest, MatchesPerlinsReferenceCode) {
  const PerlinNoise noise(12345);
  const LatticeHash table(12345);
  Prng rng(21);
  for (int i = 0; i < 50000; ++i) {
    const glm::dvec3 p = testing::RandomPoint(rng, i % 2 == 0 ? 10.0 : 1e5);
    const double reference = std::clamp(ReferencePerlin(table, p.x, p.y, p.z), -1.0, 1.0);
    ASSERT_EQ(SampleAt(noise, p), reference) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(PerlinNoiseTest, RangeIsWithinMinusOneOneAndWellSpread) {
  const PerlinNoise noise(1);
  Prng rng(31);
  double lo = 1, hi = -1;
  for (int i = 0; i < 200000; ++i) {
    const double v = SampleAt(noise, testing::RandomPoint(rng, 300.0));
    ASSERT_GE(v, -1.0);
    ASSERT_LE(v, 1.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LT(lo, -0.8);
  EXPECT_GT(hi, 0.8);
}

TEST(PerlinNoiseTest, ZeroOnLatticePointsAndPeriodic256) {
  const PerlinNoise noise(5);
  for (int x = -300; x <= 300; x += 37) {
    EXPECT_EQ(noise.Sample(x, -x, 2 * x + 1), 0.0);
  }
  // Dyadic coordinates, so shifting by 256 is exact and the samples must be identical;
  // covers the wrap of negative cells through & 255.
  Prng rng(8);
  for (int i = 0; i < 1000; ++i) {
    const double x =
        static_cast<double>(static_cast<int64_t>(rng.Below(1 << 20)) - (1 << 19)) / 1024;
    const double y = static_cast<double>(rng.Below(1 << 18)) / 1024;
    const double z = -static_cast<double>(rng.Below(1 << 18)) / 1024;
    const double v = noise.Sample(x, y, z);
    ASSERT_EQ(noise.Sample(x + 256, y, z), v);
    ASSERT_EQ(noise.Sample(x, y - 512, z), v);
    ASSERT_EQ(noise.Sample(x, y, z + 256 * 1000), v);
  }
}

TEST(PerlinNoiseTest, LipschitzBoundHoldsAndIsNotLoose) {
  const PerlinNoise noise(77);
  const auto f = [&](const glm::dvec3& p) { return SampleAt(noise, p); };
  const testing::LipschitzStats stats =
      testing::MeasureLipschitz(f, PerlinNoise::kLipschitz, 123, 200000, 100.0);
  EXPECT_EQ(stats.violations, 0) << "max ratio " << stats.max_ratio;
  // Random pairs get within reach of the worst case, so half the bound would fail.
  EXPECT_GT(stats.max_ratio, 0.6);
}

// The Lipschitz check catches a discontinuity: the same noise with a 0.01 step at x = 0.5.
TEST(PerlinNoiseTest, LipschitzCheckCatchesAJump) {
  const PerlinNoise noise(77);
  const auto f = [&](const glm::dvec3& p) { return SampleAt(noise, p) + (p.x > 0.5 ? 1e-2 : 0); };
  const testing::LipschitzStats stats =
      testing::MeasureLipschitz(f, PerlinNoise::kLipschitz, 123, 200000, 1.0);
  EXPECT_GT(stats.violations, 0);
}

TEST(PerlinNoiseTest, SeedsSelectFields) {
  const PerlinNoise a(1);
  const PerlinNoise b(1);
  const PerlinNoise c(2);
  Prng rng(4);
  int differ = 0;
  constexpr int kPoints = 1000;
  for (int i = 0; i < kPoints; ++i) {
    const glm::dvec3 p = testing::RandomPoint(rng, 50.0);
    ASSERT_EQ(SampleAt(a, p), SampleAt(b, p));
    differ += SampleAt(a, p) != SampleAt(c, p);
  }
  EXPECT_EQ(differ, kPoints);
}

}  // namespace
}  // namespace cave
