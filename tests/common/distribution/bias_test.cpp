#include "common/distribution/bias.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace cave {
namespace {

// Parameters from the thesis's figures (3.24-3.29 use b = 0.5 ... 0.0005) and around.
constexpr double kParams[] = {0.0005, 0.005, 0.05, 0.2, 0.5, 0.8, 0.95, 0.9995};

TEST(BiasTest, Endpoints) {
  for (double b : kParams) {
    EXPECT_EQ(Bias(0.0, b), 0.0) << b;
    EXPECT_EQ(Bias(1.0, b), 1.0) << b;
    // Exactly b in exact arithmetic; pow(0.5, log(b) / log(0.5)) rounds twice.
    EXPECT_NEAR(Bias(0.5, b), b, 4 * b * 0x1p-52) << b;
  }
}

TEST(BiasTest, HalfIsIdentity) {
  for (double t = 0; t <= 1; t += 1.0 / 64) EXPECT_EQ(Bias(t, 0.5), t);
}

TEST(BiasTest, SmallBiasPullsDown) {
  // b < 0.5: exponent > 1, so the curve lies below the diagonal (Fig. 3.1c: b = 0.05
  // keeps most of the sphere's interior at low bias values).
  for (double t = 1.0 / 16; t < 1; t += 1.0 / 16) {
    EXPECT_LT(Bias(t, 0.05), t);
    EXPECT_GT(Bias(t, 0.95), t);
  }
  EXPECT_NEAR(Bias(0.25, 0.05), std::pow(0.25, std::log(0.05) / std::log(0.5)), 0);
}

// True iff f(t) never decreases on a 1/4096 grid of [0, 1] and increases overall.
bool IsIncreasingOnGrid(const std::function<double(double)>& f) {
  double previous = f(0);
  for (int i = 1; i <= 4096; ++i) {
    const double value = f(i / 4096.0);
    if (value < previous) return false;
    previous = value;
  }
  return f(1) > f(0);
}

TEST(BiasTest, IncreasingInT) {
  for (double b : kParams) {
    EXPECT_TRUE(IsIncreasingOnGrid([b](double t) { return Bias(t, b); })) << b;
  }
}

TEST(BiasTest, MonotonicityCheckCatchesADecreasingCurve) {
  EXPECT_FALSE(IsIncreasingOnGrid([](double t) { return Bias(1 - t, 0.3); }));
  EXPECT_FALSE(IsIncreasingOnGrid([](double t) { return t < 0.7 ? t : t - 0.01; }));
}

TEST(GainTest, EndpointsMiddleAndIdentity) {
  for (double g : kParams) {
    EXPECT_EQ(Gain(0.0, g), 0.0) << g;
    EXPECT_EQ(Gain(0.5, g), 0.5) << g;
    EXPECT_EQ(Gain(1.0, g), 1.0) << g;
  }
  for (double t = 0; t <= 1; t += 1.0 / 64) EXPECT_EQ(Gain(t, 0.5), t);
}

TEST(GainTest, SymmetricAboutTheMiddle) {
  for (double g : kParams) {
    for (int i = 0; i <= 64; ++i) {
      const double t = i / 64.0;
      EXPECT_NEAR(Gain(1 - t, g), 1 - Gain(t, g), 1e-15) << g << " " << t;
    }
  }
}

TEST(GainTest, IncreasingAndSharpeningAboveHalf) {
  for (double g : kParams) {
    EXPECT_TRUE(IsIncreasingOnGrid([g](double t) { return Gain(t, g); })) << g;
  }
  // g > 0.5 pushes values away from the middle, g < 0.5 towards it.
  EXPECT_LT(Gain(0.25, 0.8), 0.25);
  EXPECT_GT(Gain(0.75, 0.8), 0.75);
  EXPECT_GT(Gain(0.25, 0.2), 0.25);
  EXPECT_LT(Gain(0.75, 0.2), 0.75);
  // Gain(0.25, g) = Bias(0.5, 1 - g) / 2 = (1 - g) / 2.
  EXPECT_NEAR(Gain(0.25, 0.8), 0.1, 1e-15);
}

}  // namespace
}  // namespace cave
