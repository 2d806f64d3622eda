#include "common/noise/simplex_noise.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/common/noise/noise_test_util.h"

namespace cave {
namespace {

using testing::kGoldenPoints;

double SampleAt(const SimplexNoise& noise, const glm::dvec3& p) {
  return noise.Sample(p.x, p.y, p.z);
}

// Recorded once with printf("%.17g") from this implementation; EXPECT_EQ compares bits.
constexpr double kGoldenSeed1[8] = {
    -0.23804749857986901, 0.10309282352404336,  -0.1929708248230447, -0.11854936903053176,
    -0.4377578593285309,  -0.18481228916362971, 0.35632768435418438, -0.024022309313011494};
constexpr double kGoldenSeed12345[8] = {
    -0.087836799518561659, 0.10264021437599821,  -0.29765701291390906, 0.41267999399592509,
    0.18936996802637471,   -0.36292348011000591, -0.29272583859685658, 0.019217847450409199};

TEST(SimplexNoiseTest, GoldenValues) {
  const SimplexNoise seed1(1);
  const SimplexNoise seed12345(12345);
  for (size_t i = 0; i < kGoldenPoints.size(); ++i) {
    EXPECT_EQ(SampleAt(seed1, kGoldenPoints[i]), kGoldenSeed1[i]) << "point " << i;
    EXPECT_EQ(SampleAt(seed12345, kGoldenPoints[i]), kGoldenSeed12345[i]) << "point " << i;
  }
}

TEST(SimplexNoiseTest, GoldenValuesCatchAChangedSeed) {
  const SimplexNoise seed2(2);
  int matches = 0;
  for (size_t i = 0; i < kGoldenPoints.size(); ++i) {
    matches += SampleAt(seed2, kGoldenPoints[i]) == kGoldenSeed1[i];
  }
  EXPECT_EQ(matches, 0);
}

// Gustavson's SimplexNoise1234 noise(x, y, z) (2005) with its if-tree and early-outs,
// on our table, with a configurable falloff radius and scale.
double ReferenceSimplex(const LatticeHash& perm, double radius2, double scale, double x, double y,
                        double z) {
  static constexpr int grad3[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0},
                                       {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                       {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
  const double F3 = 1.0 / 3.0, G3 = 1.0 / 6.0;
  const double s = (x + y + z) * F3;
  const int64_t i = static_cast<int64_t>(std::floor(x + s));
  const int64_t j = static_cast<int64_t>(std::floor(y + s));
  const int64_t k = static_cast<int64_t>(std::floor(z + s));
  const double t = static_cast<double>(i + j + k) * G3;
  const double x0 = x - (static_cast<double>(i) - t);
  const double y0 = y - (static_cast<double>(j) - t);
  const double z0 = z - (static_cast<double>(k) - t);
  int i1, j1, k1, i2, j2, k2;
  if (x0 >= y0) {
    if (y0 >= z0) {
      i1 = 1, j1 = 0, k1 = 0, i2 = 1, j2 = 1, k2 = 0;
    } else if (x0 >= z0) {
      i1 = 1, j1 = 0, k1 = 0, i2 = 1, j2 = 0, k2 = 1;
    } else {
      i1 = 0, j1 = 0, k1 = 1, i2 = 1, j2 = 0, k2 = 1;
    }
  } else {
    if (y0 < z0) {
      i1 = 0, j1 = 0, k1 = 1, i2 = 0, j2 = 1, k2 = 1;
    } else if (x0 < z0) {
      i1 = 0, j1 = 1, k1 = 0, i2 = 0, j2 = 1, k2 = 1;
    } else {
      i1 = 0, j1 = 1, k1 = 0, i2 = 1, j2 = 1, k2 = 0;
    }
  }
  const double xs[4] = {x0, x0 - i1 + G3, x0 - i2 + 2.0 * G3, x0 - 1.0 + 3.0 * G3};
  const double ys[4] = {y0, y0 - j1 + G3, y0 - j2 + 2.0 * G3, y0 - 1.0 + 3.0 * G3};
  const double zs[4] = {z0, z0 - k1 + G3, z0 - k2 + 2.0 * G3, z0 - 1.0 + 3.0 * G3};
  const int ii = static_cast<int>(i & 255), jj = static_cast<int>(j & 255),
            kk = static_cast<int>(k & 255);
  const int gi[4] = {perm[ii + perm[jj + perm[kk]]] % 12,
                     perm[ii + i1 + perm[jj + j1 + perm[kk + k1]]] % 12,
                     perm[ii + i2 + perm[jj + j2 + perm[kk + k2]]] % 12,
                     perm[ii + 1 + perm[jj + 1 + perm[kk + 1]]] % 12};
  double n = 0;
  for (int c = 0; c < 4; ++c) {
    double tc = radius2 - xs[c] * xs[c] - ys[c] * ys[c] - zs[c] * zs[c];
    if (tc < 0) continue;  // n += 0; contributions added in corner order as below
    tc *= tc;
    n += tc * tc * (grad3[gi[c]][0] * xs[c] + grad3[gi[c]][1] * ys[c] + grad3[gi[c]][2] * zs[c]);
  }
  return scale * n;
}

TEST(SimplexNoiseTest, MatchesGustavsonsAlgorithmWithRadius05) {
  const SimplexNoise noise(12345);
  const LatticeHash table(12345);
  Prng rng(22);
  for (int i = 0; i < 50000; ++i) {
    glm::dvec3 p = testing::RandomPoint(rng, i % 2 == 0 ? 10.0 : 1e5);
    if (i % 5 == 0) p.y = p.x;  // ties in the corner ordering
    const double reference =
        std::clamp(ReferenceSimplex(table, 0.5, 76.88, p.x, p.y, p.z), -1.0, 1.0);
    // Not bit-exact by construction: the reference skips negative corners instead of
    // adding +-0, which can only change the sign of a zero; == ignores that.
    ASSERT_EQ(SampleAt(noise, p), reference) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(SimplexNoiseTest, RangeIsWithinMinusOneOneAndWellSpread) {
  const SimplexNoise noise(1);
  Prng rng(32);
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

TEST(SimplexNoiseTest, LipschitzBoundHoldsAndIsNotLoose) {
  const SimplexNoise noise(77);
  const auto f = [&](const glm::dvec3& p) { return SampleAt(noise, p); };
  const testing::LipschitzStats stats =
      testing::MeasureLipschitz(f, SimplexNoise::kLipschitz, 124, 200000, 100.0);
  EXPECT_EQ(stats.violations, 0) << "max ratio " << stats.max_ratio;
  EXPECT_GT(stats.max_ratio, 0.6);
}

// Number of steps along p + k * step * dir (k < steps) whose change exceeds
// bound * step: finds jumps that random pairs are unlikely to straddle.
template <typename F>
int JumpsAlongLine(const F& f, double bound, glm::dvec3 p, const glm::dvec3& dir, double step,
                   int steps) {
  int jumps = 0;
  double previous = f(p);
  for (int k = 1; k < steps; ++k) {
    const glm::dvec3 q = p + (k * step) * dir;
    const double value = f(q);
    const double distance = glm::length(q - (p + ((k - 1) * step) * dir));
    jumps += std::abs(value - previous) > bound * distance + testing::kRoundingSlack;
    previous = value;
  }
  return jumps;
}

int JumpsOnRandomLines(double radius2, double scale) {
  const LatticeHash table(3);
  const auto f = [&](const glm::dvec3& p) {
    return ReferenceSimplex(table, radius2, scale, p.x, p.y, p.z);
  };
  Prng rng(41);
  int jumps = 0;
  for (int line = 0; line < 4; ++line) {
    const glm::dvec3 start = testing::RandomPoint(rng, 20.0);
    jumps += JumpsAlongLine(f, SimplexNoise::kLipschitz, start, testing::RandomUnitVector(rng),
                            1e-6, 250000);
  }
  return jumps;
}

// Why the falloff is 0.5: Gustavson's 0.6 (with his scale 32) jumps across simplex
// faces, which this check detects; 0.5 passes the same check.
TEST(SimplexNoiseTest, Radius05IsContinuousWhereGustavsons06Jumps) {
  EXPECT_EQ(JumpsOnRandomLines(0.5, 76.88), 0);
  EXPECT_GT(JumpsOnRandomLines(0.6, 32.0), 0);
}

TEST(SimplexNoiseTest, NearZeroAtLatticeVertices) {
  const SimplexNoise noise(6);
  // Integer points with x + y + z divisible by 3 are vertices of the skewed lattice.
  for (int a = -20; a <= 20; a += 7) {
    for (int b = -20; b <= 20; b += 5) {
      const int c = 2 * a - b;  // a + b + c = 3a
      EXPECT_LT(std::abs(noise.Sample(a, b, c)), 1e-12) << a << " " << b << " " << c;
    }
  }
}

TEST(SimplexNoiseTest, SeedsSelectFields) {
  const SimplexNoise a(1);
  const SimplexNoise b(1);
  const SimplexNoise c(2);
  Prng rng(4);
  int differ = 0;
  constexpr int kPoints = 1000;
  for (int i = 0; i < kPoints; ++i) {
    const glm::dvec3 p = testing::RandomPoint(rng, 50.0);
    ASSERT_EQ(SampleAt(a, p), SampleAt(b, p));
    differ += SampleAt(a, p) != SampleAt(c, p);
  }
  // Where only one corner is within reach (the 0.5 falloff leaves many such points), two
  // tables that happen to give that corner the same gradient (1 in 12) agree exactly.
  EXPECT_GT(differ, kPoints * 97 / 100);
}

}  // namespace
}  // namespace cave
