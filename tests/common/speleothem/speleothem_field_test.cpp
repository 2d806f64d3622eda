#include "common/speleothem/speleothem_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "common/distribution/bias.h"
#include "common/noise/prng.h"
#include "common/speleothem/stalactite_profile.h"

namespace cave {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A box cave with a flat roof: centre (32, 32, 32), half-extents (32, 32, 32). With
// bias 0.5 the wall level is t = 0.5, so every column over the middle (|dx|, |dz| < 16)
// has its ceiling at y = 48 and its floor at 16, and t reaches 1 at y = 64 and 0.
Foundation BoxCave() {
  Foundation f;
  f.shapes.push_back(Box{glm::dvec3(32.0), glm::dvec3(32.0)});
  return f;
}

SpeleothemParams OneFamily(int count, double min_radius, double max_radius, double scale,
                           uint64_t seed = 1) {
  SpeleothemParams p;
  p.families = {{count, min_radius, max_radius, scale}};
  p.seed = seed;
  return p;
}

// The map value the field should hold at cell (x, z): the sum of every stalactite's
// profile at the cell centre.
double ExpectedHeight(const SpeleothemField& field, int x, int z) {
  double sum = 0.0;
  for (const Stalactite& s : field.stalactites()) {
    const double d = glm::length(glm::dvec2(x + 0.5, z + 0.5) - s.centre);
    sum += StalactiteProfile(s.radius, s.scale, d);
  }
  return sum;
}

TEST(WallLevelTest, IsWhereTheBiasIsOneHalf) {
  EXPECT_EQ(WallLevel(0.5), 0.5);
  EXPECT_NEAR(WallLevel(0.05), 0.851820754699152247, 1e-15);  // mpmath
  for (double b : {0.0005, 0.05, 0.2, 0.8, 0.95}) {
    EXPECT_NEAR(Bias(WallLevel(b), b), 0.5, 1e-14) << b;
  }
}

TEST(SpeleothemFieldTest, PlacesTheRequestedStalactitesInTheFootprint) {
  SpeleothemParams p = OneFamily(40, 2.0, 6.0, 1.0);
  p.families.push_back({25, 8.0, 9.0, 0.5});
  const SpeleothemField field(p, BoxCave(), WallLevel(0.5), {10, -20}, {50, 30}, 0, 64);
  ASSERT_EQ(field.stalactites().size(), 65u);
  for (size_t i = 0; i < field.stalactites().size(); ++i) {
    const Stalactite& s = field.stalactites()[i];
    EXPECT_GE(s.centre.x, 10.0);
    EXPECT_LT(s.centre.x, 50.0);
    EXPECT_GE(s.centre.y, -20.0);
    EXPECT_LT(s.centre.y, 30.0);
    const SpeleothemFamily& f = p.families[i < 40 ? 0 : 1];
    EXPECT_GE(s.radius, f.min_radius);
    EXPECT_LE(s.radius, f.max_radius);
    EXPECT_EQ(s.scale, f.scale);
  }
}

TEST(SpeleothemFieldTest, SingleStalactiteMapIsItsProfile) {
  const SpeleothemField field(OneFamily(1, 4.0, 4.0, 3.0), BoxCave(), WallLevel(0.5), {0, 0},
                              {64, 64}, 0, 64);
  ASSERT_EQ(field.stalactites().size(), 1u);
  const Stalactite& s = field.stalactites()[0];
  EXPECT_EQ(s.radius, 4.0);
  // By hand: cells at a few offsets from the one holding the centre.
  const int cx = static_cast<int>(std::floor(s.centre.x));
  const int cz = static_cast<int>(std::floor(s.centre.y));
  ASSERT_TRUE(cx >= 5 && cx < 59 && cz >= 5 && cz < 59) << "seed puts the centre near an edge";
  struct Offset {
    int dx, dz;
  };
  for (const Offset o : {Offset{0, 0}, Offset{1, 0}, Offset{0, -2}, Offset{2, 2}, Offset{-3, 1},
                         Offset{5, 0}, Offset{0, 5}, Offset{-4, -4}}) {
    const double d = std::hypot(cx + o.dx + 0.5 - s.centre.x, cz + o.dz + 0.5 - s.centre.y);
    const double expected = d < 1.0   ? StalactiteHeight(4.0, 3.0)
                            : d < 4.0 ? StalactiteLength(4.0, 3.0) - StalactiteLength(d, 3.0)
                                      : 0.0;
    EXPECT_NEAR(field.Height(cx + o.dx, cz + o.dz), expected, 1e-12) << o.dx << "," << o.dz;
  }
  // And everywhere: non-zero exactly within the radius.
  int covered = 0;
  for (int z = 0; z < 64; ++z) {
    for (int x = 0; x < 64; ++x) {
      EXPECT_NEAR(field.Height(x, z), ExpectedHeight(field, x, z), 1e-12) << x << "," << z;
      covered += field.Height(x, z) > 0.0;
    }
  }
  EXPECT_GE(covered, 44);  // about pi * 4^2 = 50 cell centres
  EXPECT_LE(covered, 57);
}

TEST(SpeleothemFieldTest, OverlappingStalactitesAdd) {
  // A 4 x 4 footprint under three radius >= 6 stalactites: every cell is covered by all
  // three, and their discs reach far outside the footprint (clipped).
  const SpeleothemField field(OneFamily(3, 6.0, 10.0, 2.0), BoxCave(), WallLevel(0.5), {30, 30},
                              {34, 34}, 0, 64);
  ASSERT_EQ(field.stalactites().size(), 3u);
  for (int z = 30; z < 34; ++z) {
    for (int x = 30; x < 34; ++x) {
      double largest = 0.0;
      for (const Stalactite& s : field.stalactites()) {
        const double d = glm::length(glm::dvec2(x + 0.5, z + 0.5) - s.centre);
        largest = std::max(largest, StalactiteProfile(s.radius, s.scale, d));
      }
      EXPECT_NEAR(field.Height(x, z), ExpectedHeight(field, x, z), 1e-12);
      EXPECT_GT(field.Height(x, z), largest + 1e-9);  // more than any single one
    }
  }
}

TEST(SpeleothemFieldTest, DeterministicAndSeeded) {
  const SpeleothemParams p = DefaultSpeleothemParams(64.0, 42);
  const SpeleothemField a(p, BoxCave(), WallLevel(0.5), {0, 0}, {64, 64}, 0, 64);
  const SpeleothemField b(p, BoxCave(), WallLevel(0.5), {0, 0}, {64, 64}, 0, 64);
  SpeleothemParams q = p;
  q.seed = 43;
  const SpeleothemField c(q, BoxCave(), WallLevel(0.5), {0, 0}, {64, 64}, 0, 64);
  int differ = 0;
  for (int z = 0; z < 64; ++z) {
    for (int x = 0; x < 64; ++x) {
      EXPECT_EQ(a.Height(x, z), b.Height(x, z));
      differ += a.Height(x, z) != c.Height(x, z);
    }
  }
  EXPECT_GT(differ, 500);
}

TEST(SpeleothemFieldTest, EditingOneFamilyKeepsTheOthers) {
  SpeleothemParams p = OneFamily(5, 2.0, 4.0, 1.0);
  p.families.push_back({5, 6.0, 8.0, 1.0});
  SpeleothemParams q = p;
  q.families[0].count = 9;
  const SpeleothemField a(p, BoxCave(), WallLevel(0.5), {0, 0}, {64, 64}, 0, 64);
  const SpeleothemField b(q, BoxCave(), WallLevel(0.5), {0, 0}, {64, 64}, 0, 64);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(a.stalactites()[k].centre, b.stalactites()[k].centre);
    EXPECT_EQ(a.stalactites()[5 + k].centre, b.stalactites()[9 + k].centre);
    EXPECT_EQ(a.stalactites()[5 + k].radius, b.stalactites()[9 + k].radius);
  }
}

// One stalactite hanging in the middle of the box cave; returns the cell holding its
// centre.
struct BoxCaveCase {
  explicit BoxCaveCase(double scale, double ratio = 2.0)
      : field(
            [&] {
              SpeleothemParams p = OneFamily(1, 4.0, 4.0, scale, 3);
              p.ratio = ratio;
              return p;
            }(),
            BoxCave(), WallLevel(0.5), {24, 24}, {40, 40}, -8, 72) {
    const Stalactite& s = field.stalactites()[0];
    x = static_cast<int>(std::floor(s.centre.x));
    z = static_cast<int>(std::floor(s.centre.y));
    h = field.Height(x, z);
  }
  bool StoneAt(double y) const { return field.IsStone({x + 0.5, y, z + 0.5}); }

  SpeleothemField field;
  int x, z;
  double h;
};

TEST(SpeleothemFieldTest, BoxCaveCeilingFloorAndAnchors) {
  const BoxCaveCase c(3.0);
  ASSERT_GT(c.h, 0.0);
  EXPECT_NEAR(c.field.Ceiling(c.x, c.z), 48.0, 1e-6);
  EXPECT_NEAR(c.field.Floor(c.x, c.z), 16.0, 1e-6);
  // Anchors: at or beyond t = 1 (y = 64 and 0), within the 1/16-voxel tolerance.
  EXPECT_GE(c.field.CeilingAnchor(c.x, c.z), 64.0);
  EXPECT_LE(c.field.CeilingAnchor(c.x, c.z), 64.0 + 1.0 / 16);
  EXPECT_LE(c.field.FloorAnchor(c.x, c.z), 0.0);
  EXPECT_GE(c.field.FloorAnchor(c.x, c.z), -1.0 / 16);
}

TEST(SpeleothemFieldTest, StalactiteHangsFromTheCeiling) {
  const BoxCaveCase c(3.0);
  const double ceiling = c.field.Ceiling(c.x, c.z);
  EXPECT_NEAR(c.h, StalactiteHeight(4.0, 3.0), 1e-12);  // the centre is within 1 of the cell's
  EXPECT_TRUE(c.StoneAt(ceiling - 1e-3));
  EXPECT_TRUE(c.StoneAt(ceiling - c.h / 2));
  EXPECT_TRUE(c.StoneAt(ceiling - c.h + 1e-3));
  EXPECT_FALSE(c.StoneAt(ceiling - c.h - 1e-3));
  EXPECT_FALSE(c.StoneAt(ceiling - c.h - 5));
  // Rooted up to the anchor, not beyond.
  EXPECT_TRUE(c.StoneAt(ceiling + 5));
  EXPECT_TRUE(c.StoneAt(63.9));
  EXPECT_FALSE(c.StoneAt(c.field.CeilingAnchor(c.x, c.z) + 1e-3));
  // The middle of the cave stays air.
  EXPECT_FALSE(c.StoneAt(32.0));
}

TEST(SpeleothemFieldTest, StalagmiteIsRatioTimesTheStalactite) {
  for (double ratio : {1.5, 2.0, 3.0}) {
    const BoxCaveCase c(3.0, ratio);
    const double floor = c.field.Floor(c.x, c.z);
    ASSERT_LT(floor + ratio * c.h, c.field.Ceiling(c.x, c.z) - c.h) << "would be a column";
    EXPECT_TRUE(c.StoneAt(floor + 1e-3)) << ratio;
    EXPECT_TRUE(c.StoneAt(floor + ratio * c.h - 1e-3)) << ratio;
    EXPECT_FALSE(c.StoneAt(floor + ratio * c.h + 1e-3)) << ratio;
    EXPECT_TRUE(c.StoneAt(floor - 5)) << ratio;
    EXPECT_TRUE(c.StoneAt(0.1)) << ratio;
    EXPECT_FALSE(c.StoneAt(c.field.FloorAnchor(c.x, c.z) - 1e-3)) << ratio;
  }
}

TEST(SpeleothemFieldTest, MeetingFormationsMakeAColumn) {
  const BoxCaveCase c(100.0);  // h ~ 270, far more than the 32-voxel cave height
  ASSERT_GT(c.h, 100.0);
  const double bottom = c.field.FloorAnchor(c.x, c.z), top = c.field.CeilingAnchor(c.x, c.z);
  for (double y = bottom; y <= top; y += 0.25) EXPECT_TRUE(c.StoneAt(y)) << y;
  EXPECT_TRUE(c.StoneAt(top));
  EXPECT_FALSE(c.StoneAt(top + 1e-3));
  EXPECT_FALSE(c.StoneAt(bottom - 1e-3));
}

TEST(SpeleothemFieldTest, NoStoneWithoutAFormationOrOutside) {
  const BoxCaveCase c(3.0);
  // A cell of the footprint the 4-radius stalactite does not reach.
  const int far_x = c.x < 32 ? 39 : 24, far_z = c.z < 32 ? 39 : 24;
  EXPECT_EQ(c.field.Height(far_x, far_z), 0.0);
  EXPECT_TRUE(std::isnan(c.field.Ceiling(far_x, far_z)));  // not searched
  for (double y = -8; y <= 72; y += 0.5) {
    EXPECT_FALSE(c.field.IsStone({far_x + 0.5, y, far_z + 0.5})) << y;
    EXPECT_FALSE(c.field.IsStone({100.5, y, c.z + 0.5})) << y;  // outside the footprint
  }
  EXPECT_FALSE(c.field.IsStone({kNaN, 47.0, c.z + 0.5}));
  EXPECT_FALSE(c.field.IsStone({c.x + 0.5, kNaN, c.z + 0.5}));
}

TEST(SpeleothemFieldTest, SphereCeilingAndFloorPerColumn) {
  // Sphere of radius 30 at (32, 31, 33); bias 0.05. A column at horizontal offset
  // (dx, dz) meets t = t_w at y = c.y +- sqrt((t_w R)^2 - dx^2 - dz^2). Tolerance 1e-6:
  // the bisection stops at 2^-24 ~ 6e-8 voxels and rounding in t adds far less except
  // in grazing columns, which are skipped (a sliver under 1/16 voxel may be missed).
  const glm::dvec3 centre(32.0, 31.0, 33.0);
  const double radius = 30.0;
  Foundation f;
  f.shapes.push_back(Sphere{centre, radius});
  const double tw = WallLevel(0.05);
  const SpeleothemField field(OneFamily(300, 5.0, 8.0, 0.5), f, WallLevel(0.05), {0, 0}, {64, 64},
                              0, 64);
  int checked = 0, outside = 0;
  for (int z = 0; z < 64; ++z) {
    for (int x = 0; x < 64; ++x) {
      if (field.Height(x, z) <= 0.0) continue;
      const double dx = x + 0.5 - centre.x, dz = z + 0.5 - centre.z;
      const double wall2 = tw * tw * radius * radius - dx * dx - dz * dz;
      if (std::abs(wall2) < 0.01) continue;  // grazing
      if (wall2 < 0.0) {
        EXPECT_TRUE(std::isnan(field.Ceiling(x, z))) << x << "," << z;
        EXPECT_TRUE(std::isnan(field.Floor(x, z))) << x << "," << z;
        EXPECT_FALSE(field.IsStone({x + 0.5, centre.y, z + 0.5}));
        ++outside;
        continue;
      }
      EXPECT_NEAR(field.Ceiling(x, z), centre.y + std::sqrt(wall2), 1e-6) << x << "," << z;
      EXPECT_NEAR(field.Floor(x, z), centre.y - std::sqrt(wall2), 1e-6) << x << "," << z;
      // The anchors lie on or just beyond the sphere itself (t = 1).
      const double shell = std::sqrt(radius * radius - dx * dx - dz * dz);
      EXPECT_GE(field.CeilingAnchor(x, z), centre.y + shell - 1e-9);
      EXPECT_LE(field.CeilingAnchor(x, z), centre.y + shell + 1.0 / 16);
      EXPECT_LE(field.FloorAnchor(x, z), centre.y - shell + 1e-9);
      EXPECT_GE(field.FloorAnchor(x, z), centre.y - shell - 1.0 / 16);
      // The formation joins the rock: stone all the way from just below the ceiling to
      // the anchor.
      const double top = field.CeilingAnchor(x, z);
      for (double y = field.Ceiling(x, z) - 1e-3; y <= top; y += 0.5) {
        EXPECT_TRUE(field.IsStone({x + 0.5, y, z + 0.5})) << x << "," << z << " " << y;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1500);
  EXPECT_GT(outside, 200);
}

TEST(SpeleothemFieldTest, EmptyFoundationHasNoFormations) {
  const SpeleothemField field(OneFamily(20, 3.0, 6.0, 1.0), Foundation{}, WallLevel(0.05), {0, 0},
                              {32, 32}, 0, 32);
  for (int z = 0; z < 32; ++z) {
    for (int x = 0; x < 32; ++x) {
      EXPECT_TRUE(std::isnan(field.Ceiling(x, z)));
      for (double y = 0.5; y < 32; y += 4) EXPECT_FALSE(field.IsStone({x + 0.5, y, z + 0.5}));
    }
  }
}

}  // namespace
}  // namespace cave

namespace cave {
namespace {

TEST(SpeleothemFieldAnyFormation, MatchesBruteForceOverBoxes) {
  const SpeleothemField field(OneFamily(6, 3.0, 6.0, 1.0), BoxCave(), WallLevel(0.5), {0, 0},
                              {64, 64}, 0, 64);
  Prng rng(17);
  int hits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const glm::ivec2 lo(static_cast<int>(rng.Below(80)) - 8, static_cast<int>(rng.Below(80)) - 8);
    const glm::ivec2 hi =
        lo + glm::ivec2(1 + static_cast<int>(rng.Below(12)), 1 + static_cast<int>(rng.Below(12)));
    bool expected = false;
    for (int z = std::max(lo.y, 0); z < std::min(hi.y, 64); ++z)
      for (int x = std::max(lo.x, 0); x < std::min(hi.x, 64); ++x)
        expected = expected || field.Height(x, z) > 0.0;
    EXPECT_EQ(field.AnyFormation(lo, hi), expected) << lo.x << "," << lo.y;
    hits += expected;
  }
  EXPECT_GT(hits, 20);  // the test exercises both answers
}

}  // namespace
}  // namespace cave
