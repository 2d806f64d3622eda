#include "common/speleothem/speleothem_params.h"

#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "common/speleothem/stalactite_profile.h"

namespace cave {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SpeleothemParams Valid() {
  SpeleothemParams p;
  p.families = {{10, 5.0, 10.0, 10.0}, {3, 20.0, 50.0, 0.5}};
  return p;
}

TEST(SpeleothemParamsTest, ValidParamsPass) {
  EXPECT_TRUE(CheckSpeleothemParams(Valid()).has_value());
  EXPECT_TRUE(CheckSpeleothemParams(SpeleothemParams{}).has_value());  // no stalactites
  SpeleothemParams edges = Valid();
  edges.families = {{0, 1.5, 1.5, 1e3}, {10000, 1e4, 1e4, 1e-9}};
  edges.ratio = 10.0;
  EXPECT_TRUE(CheckSpeleothemParams(edges).has_value());
}

TEST(SpeleothemParamsTest, RejectsBadValues) {
  const std::vector<std::function<void(SpeleothemParams&)>> breakers = {
      [](SpeleothemParams& p) { p.families[1].count = -1; },
      [](SpeleothemParams& p) { p.families[0].count = 10001; },
      [](SpeleothemParams& p) { p.families[0].min_radius = 1.0; },
      [](SpeleothemParams& p) { p.families[0].min_radius = -5.0; },
      [](SpeleothemParams& p) { p.families[0].min_radius = kNaN; },
      [](SpeleothemParams& p) { p.families[0].max_radius = kNaN; },
      [](SpeleothemParams& p) { p.families[0].max_radius = 4.0; },  // < min
      [](SpeleothemParams& p) { p.families[1].max_radius = 1e4 + 1; },
      [](SpeleothemParams& p) { p.families[1].min_radius = p.families[1].max_radius = kInf; },
      [](SpeleothemParams& p) { p.families[0].scale = 0.0; },
      [](SpeleothemParams& p) { p.families[0].scale = -1.0; },
      [](SpeleothemParams& p) { p.families[0].scale = kNaN; },
      [](SpeleothemParams& p) { p.families[0].scale = 1001.0; },
      [](SpeleothemParams& p) { p.ratio = 1.0; },
      [](SpeleothemParams& p) { p.ratio = 0.5; },
      [](SpeleothemParams& p) { p.ratio = 10.5; },
      [](SpeleothemParams& p) { p.ratio = kNaN; },
      [](SpeleothemParams& p) { p.ratio = kInf; },
      [](SpeleothemParams& p) { p.families.resize(17, p.families[0]); },
  };
  for (size_t i = 0; i < breakers.size(); ++i) {
    SpeleothemParams p = Valid();
    breakers[i](p);
    const Status error = CheckSpeleothemParams(p);
    ASSERT_FALSE(error.has_value()) << "breaker " << i;
    EXPECT_FALSE(error.error().empty()) << "breaker " << i;
  }
}

TEST(SpeleothemParamsTest, DefaultsAreValidAtEverySize) {
  for (double size : {1.0, 8.0, 64.0, 100.0, 128.0, 512.0, 4096.0, 1e5}) {
    const SpeleothemParams p = DefaultSpeleothemParams(size, 7);
    EXPECT_TRUE(CheckSpeleothemParams(p).has_value()) << size;
    EXPECT_EQ(p.seed, 7u);
    EXPECT_EQ(p.families.size(), 3u);
  }
}

TEST(SpeleothemParamsTest, DefaultsFollowFigure56) {
  // On a 500-wide map the radii are Fig. 5.6's.
  const SpeleothemParams p = DefaultSpeleothemParams(500.0, 1);
  ASSERT_EQ(p.families.size(), 3u);
  const double radii[3][2] = {{20, 50}, {10, 20}, {5, 10}};
  const double aspect[3] = {1.2, 1.6, 5.0};
  for (int i = 0; i < 3; ++i) {
    const SpeleothemFamily& f = p.families[i];
    EXPECT_NEAR(f.min_radius, radii[i][0], 1e-12) << i;
    EXPECT_NEAR(f.max_radius, radii[i][1], 1e-12) << i;
    EXPECT_NEAR(StalactiteHeight(f.max_radius, f.scale) / f.max_radius, aspect[i], 1e-12) << i;
    EXPECT_GT(f.count, 0) << i;
  }
  // Fig. 5.6's stocky and medium scales give those aspects (0.5 -> 1.24, 1 -> 1.63).
  EXPECT_NEAR(p.families[0].scale, 0.5, 0.02);
  EXPECT_NEAR(p.families[1].scale, 1.0, 0.02);
}

TEST(SpeleothemParamsTest, DefaultsScaleWithTheCave) {
  const SpeleothemParams small = DefaultSpeleothemParams(64.0, 1);
  const SpeleothemParams large = DefaultSpeleothemParams(1000.0, 1);
  for (int i = 0; i < 3; ++i) {
    const SpeleothemFamily& s = small.families[i];
    const SpeleothemFamily& l = large.families[i];
    EXPECT_GE(s.min_radius, 1.5);
    EXPECT_LT(s.max_radius, l.max_radius);
    // Same length / radius at each family's largest radius.
    EXPECT_NEAR(StalactiteHeight(s.max_radius, s.scale) / s.max_radius,
                StalactiteHeight(l.max_radius, l.scale) / l.max_radius, 1e-12);
    // Unclamped radii keep counts size-independent.
    EXPECT_EQ(DefaultSpeleothemParams(2000.0, 1).families[i].count, l.count) << i;
  }
  // The 64-voxel cave still gets a few dozen stalactites in all.
  int total = 0;
  for (const SpeleothemFamily& f : small.families) total += f.count;
  EXPECT_GE(total, 30);
  EXPECT_LE(total, 300);
}

}  // namespace
}  // namespace cave
