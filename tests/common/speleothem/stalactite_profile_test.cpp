#include "common/speleothem/stalactite_profile.h"

#include <gtest/gtest.h>

namespace cave {
namespace {

// Radius/scale pairs of thesis Figs. 5.5 and 5.6, plus small radii near the 1.5 floor.
struct RadiusScale {
  double radius, scale;
};
constexpr RadiusScale kCases[] = {{1.5, 100.0}, {3.0, 17.0}, {5.0, 10.0}, {10.0, 5.0},
                                  {20.0, 1.0},  {50.0, 0.5}, {37.3, 0.75}};

// Reference values of eq. 5.1 from an independent evaluation at 30 significant digits
// (Python mpmath).
TEST(StalactiteProfileTest, GoldenLengths) {
  EXPECT_DOUBLE_EQ(StalactiteLength(1.0, 1.0), -0.25);
  EXPECT_NEAR(StalactiteLength(2.0, 1.0), 0.0714314626874618359, 1e-15);
  EXPECT_NEAR(StalactiteLength(5.0, 10.0), 29.5191275768004752, 1e-13);
  EXPECT_NEAR(StalactiteLength(10.0, 10.0), 107.491429772950005, 1e-12);
  EXPECT_NEAR(StalactiteLength(20.0, 1.0), 32.3496238271248284, 1e-13);
  EXPECT_NEAR(StalactiteLength(50.0, 0.5), 61.6375427237819581, 1e-13);
  EXPECT_NEAR(StalactiteLength(0.5, 2.0), -0.202547535033501489, 1e-15);
  // h(0) = l(R) - l(1) = l(R) + scale / 4.
  EXPECT_NEAR(StalactiteHeight(10.0, 10.0), 107.491429772950005 + 2.5, 1e-12);
}

TEST(StalactiteProfileTest, LengthHasItsMinimumAtOne) {
  for (double scale : {0.5, 1.0, 10.0}) {
    const double at_one = StalactiteLength(1.0, scale);
    for (double eps : {1e-4, 1e-2, 0.5}) {
      EXPECT_GT(StalactiteLength(1.0 + eps, scale), at_one) << scale << " " << eps;
      EXPECT_GT(StalactiteLength(1.0 - eps, scale), at_one) << scale << " " << eps;
    }
  }
}

TEST(StalactiteProfileTest, ZeroAtAndBeyondTheRim) {
  for (const RadiusScale& c : kCases) {
    EXPECT_EQ(StalactiteProfile(c.radius, c.scale, c.radius), 0.0) << c.radius;
    EXPECT_EQ(StalactiteProfile(c.radius, c.scale, c.radius + 1e-9), 0.0) << c.radius;
    EXPECT_EQ(StalactiteProfile(c.radius, c.scale, 1e6), 0.0) << c.radius;
    EXPECT_GT(StalactiteProfile(c.radius, c.scale, c.radius * (1 - 1e-6)), 0.0) << c.radius;
  }
}

TEST(StalactiteProfileTest, NonIncreasingFromOneToTheRim) {
  for (const RadiusScale& c : kCases) {
    double previous = StalactiteProfile(c.radius, c.scale, 1.0);
    for (double d = 1.0; d <= c.radius; d += (c.radius - 1.0) / 1000) {
      const double h = StalactiteProfile(c.radius, c.scale, d);
      EXPECT_LE(h, previous) << c.radius << " " << d;
      previous = h;
    }
  }
}

TEST(StalactiteProfileTest, TipIsFlatInsideRadiusOne) {
  for (const RadiusScale& c : kCases) {
    const double h1 = StalactiteProfile(c.radius, c.scale, 1.0);
    EXPECT_EQ(StalactiteHeight(c.radius, c.scale), h1);
    for (double d : {0.0, 1e-300, 0.25, 0.5, 0.999}) {
      EXPECT_EQ(StalactiteProfile(c.radius, c.scale, d), h1) << c.radius << " " << d;
    }
    EXPECT_GT(h1, 0.0);
  }
}

TEST(StalactiteProfileTest, ScaleIsLinear) {
  // The thesis's GET_LENGTH drops the scale; ours must apply it.
  for (double d : {0.0, 1.5, 3.0, 7.0}) {
    EXPECT_NEAR(StalactiteProfile(8.0, 4.0, d), 4.0 * StalactiteProfile(8.0, 1.0, d), 1e-12);
  }
  EXPECT_NE(StalactiteHeight(8.0, 4.0), StalactiteHeight(8.0, 1.0));
}

}  // namespace
}  // namespace cave
