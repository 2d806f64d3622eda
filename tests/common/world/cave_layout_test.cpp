#include "common/world/cave_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include <gtest/gtest.h>
#include <glm/common.hpp>

#include "common/world/primitive_index.h"
#include "tests/common/world/default_world_spec.h"
#include "tests/common/world/world_test_util.h"

namespace cave {
namespace {

using testing::PrimitivesBits;

// The layout of the embedded default world.
LayoutSpec DefaultLayout() {
  return testing::DefaultWorldSpec().layout;
}

Aabb BoundsOf(const WorldPrimitive& p) {
  Aabb b;
  ShapeBounds(p.shape, &b.lo, &b.hi);
  return b;
}

// Positive-volume overlap (touching faces do not count).
bool Overlap(const Aabb& a, const Aabb& b) {
  for (int i = 0; i < 3; ++i) {
    if (!(a.lo[i] < b.hi[i] && b.lo[i] < a.hi[i])) return false;
  }
  return true;
}

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t Find(uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Join(uint32_t a, uint32_t b) { parent[Find(a)] = Find(b); }
};

// Components of the primitives' certain-air cores: every capsule is sampled at 17
// points along its axis (where its own t is 0), and joined with every primitive whose
// normalised distance there is within that primitive's core. Returns one component id
// per primitive.
std::vector<uint32_t> CoreComponents(const std::vector<WorldPrimitive>& prims) {
  std::vector<Aabb> boxes;
  Aabb bounds = BoundsOf(prims.front());
  for (const WorldPrimitive& p : prims) {
    boxes.push_back(BoundsOf(p));
    bounds.lo = glm::min(bounds.lo, boxes.back().lo);
    bounds.hi = glm::max(bounds.hi, boxes.back().hi);
  }
  const PrimitiveIndex index(boxes, bounds);
  UnionFind uf(prims.size());
  std::vector<uint32_t> near;
  for (uint32_t i = 0; i < prims.size(); ++i) {
    const Capsule* c = std::get_if<Capsule>(&prims[i].shape);
    if (!c) continue;
    for (int k = 0; k <= 16; ++k) {
      const glm::dvec3 p = c->a + (k / 16.0) * (c->b - c->a);
      index.Query(Aabb{p, p}, &near);
      for (uint32_t j : near) {
        if (NormalisedDistance(prims[j].shape, p) <= prims[j].core) uf.Join(i, j);
      }
    }
  }
  std::vector<uint32_t> component(prims.size());
  for (uint32_t i = 0; i < prims.size(); ++i) component[i] = uf.Find(i);
  return component;
}

// The number of distinct components among the chambers.
size_t ChamberComponents(const std::vector<WorldPrimitive>& prims) {
  const std::vector<uint32_t> component = CoreComponents(prims);
  std::set<uint32_t> ids;
  for (size_t i = 0; i < prims.size(); ++i) {
    if (prims[i].chamber) ids.insert(component[i]);
  }
  return ids.size();
}

TEST(CaveLayoutTest, DefaultLayoutIsValidAndLarge) {
  const LayoutSpec layout = DefaultLayout();
  ASSERT_TRUE(CheckLayoutSpec(layout).has_value());
  const std::vector<WorldPrimitive> prims = GenerateLayout(layout, 1);
  const size_t chambers =
      std::count_if(prims.begin(), prims.end(), [](const WorldPrimitive& p) { return p.chamber; });
  EXPECT_GE(chambers, 300u);
  EXPECT_LE(prims.size(), MaxLayoutPrimitives(layout));
  // Chambers first, and a mix of kinds.
  std::set<size_t> kinds;
  for (size_t i = 0; i < prims.size(); ++i) {
    EXPECT_EQ(prims[i].chamber, i < chambers) << i;
    if (prims[i].chamber) {
      kinds.insert(prims[i].shape.index());
      EXPECT_EQ(prims[i].core, kChamberCore);
    } else {
      EXPECT_TRUE(std::holds_alternative<Capsule>(prims[i].shape));
      EXPECT_EQ(prims[i].core, kTunnelCore);
    }
  }
  EXPECT_EQ(kinds, (std::set<size_t>{0, 1, 2}));  // sphere, ellipsoid, box
}

TEST(CaveLayoutTest, SameSeedSameBitsOtherSeedDiffers) {
  const LayoutSpec layout = DefaultLayout();
  EXPECT_EQ(PrimitivesBits(GenerateLayout(layout, 7)), PrimitivesBits(GenerateLayout(layout, 7)));
  EXPECT_NE(PrimitivesBits(GenerateLayout(layout, 7)), PrimitivesBits(GenerateLayout(layout, 8)));
}

TEST(CaveLayoutTest, SeedsAreDistinct) {
  const std::vector<WorldPrimitive> prims = GenerateLayout(DefaultLayout(), 1);
  std::set<uint64_t> seeds;
  for (const WorldPrimitive& p : prims) {
    ASSERT_TRUE(p.seed);
    seeds.insert(*p.seed);
  }
  EXPECT_EQ(seeds.size(), prims.size());
}

TEST(CaveLayoutTest, EverythingInsideTheExtentAndChambersApart) {
  for (const LayoutSpec& layout : {DefaultLayout(), [] {
                                     // Crowded: most chambers find no room and are left out.
                                     LayoutSpec l = DefaultLayout();
                                     l.extent = {200.0, 100.0, 150.0};
                                     l.levels = 2;
                                     l.chambers_per_level = 200;
                                     return l;
                                   }()}) {
    ASSERT_TRUE(CheckLayoutSpec(layout).has_value());
    const std::vector<WorldPrimitive> prims = GenerateLayout(layout, 3);
    const glm::dvec3 half = 0.5 * layout.extent;
    std::vector<Aabb> chambers;
    for (const WorldPrimitive& p : prims) {
      const Aabb b = BoundsOf(p);
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(b.lo[i], -half[i]);
        EXPECT_LE(b.hi[i], half[i]);
      }
      if (p.chamber) chambers.push_back(b);
    }
    EXPECT_LE(chambers.size(), static_cast<size_t>(layout.levels * layout.chambers_per_level));
    for (size_t i = 0; i < chambers.size(); ++i) {
      for (size_t j = i + 1; j < chambers.size(); ++j) {
        EXPECT_FALSE(Overlap(chambers[i], chambers[j])) << i << " " << j;
      }
    }
  }
}

TEST(CaveLayoutTest, TunnelsConnectEveryLevelAndShaftsJoinTheLevels) {
  LayoutSpec layout = DefaultLayout();
  layout.shafts_per_level = 0;
  EXPECT_EQ(ChamberComponents(GenerateLayout(layout, 5)), static_cast<size_t>(layout.levels));
  layout.shafts_per_level = 2;
  EXPECT_EQ(ChamberComponents(GenerateLayout(layout, 5)), 1u);
}

TEST(CaveLayoutTest, ConnectivityCheckSeesABrokenTunnel) {
  // With neither loops nor shafts every tunnel is a bridge of its level's tree, so
  // dropping the middle capsule of the first tunnel splits a level.
  LayoutSpec layout = DefaultLayout();
  layout.levels = 1;
  layout.chambers_per_level = 30;
  layout.extra_connections_percent = 0;
  layout.shafts_per_level = 0;
  layout.extent.y = 60.0;
  std::vector<WorldPrimitive> prims = GenerateLayout(layout, 11);
  ASSERT_EQ(ChamberComponents(prims), 1u);
  const size_t first_tunnel =
      std::find_if(prims.begin(), prims.end(), [](const WorldPrimitive& p) { return !p.chamber; }) -
      prims.begin();
  prims.erase(prims.begin() + static_cast<std::ptrdiff_t>(first_tunnel) + 1);
  EXPECT_EQ(ChamberComponents(prims), 2u);
}

TEST(CaveLayoutTest, LoopsAndShaftsFollowTheCounts) {
  LayoutSpec layout = DefaultLayout();
  layout.levels = 2;
  layout.extent.y = 120.0;
  layout.extra_connections_percent = 0;
  layout.shafts_per_level = 0;
  const std::vector<WorldPrimitive> tree = GenerateLayout(layout, 2);
  layout.shafts_per_level = 3;
  const std::vector<WorldPrimitive> shafts = GenerateLayout(layout, 2);
  EXPECT_EQ(shafts.size(), tree.size() + 6);  // two capsules per shaft
  // The chambers do not move when tunnel or shaft parameters change.
  std::vector<WorldPrimitive> a, b;
  for (const WorldPrimitive& p : tree)
    if (p.chamber) a.push_back(p);
  layout.extra_connections_percent = 100;
  layout.tunnel_winding = 1.0;
  for (const WorldPrimitive& p : GenerateLayout(layout, 2))
    if (p.chamber) b.push_back(p);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(testing::PrimitiveBits(a[i]), testing::PrimitiveBits(b[i]));
  }
}

TEST(CaveLayoutTest, CheckRejectsBadLayouts) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto bad = [](auto edit) {
    LayoutSpec l = DefaultLayout();
    edit(l);
    return !CheckLayoutSpec(l).has_value();
  };
  EXPECT_TRUE(bad([&](LayoutSpec& l) { l.extent.x = nan; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.extent.z = -5.0; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.extent.y = 1e300; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.levels = 0; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.levels = kMaxLayoutLevels + 1; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.chambers_per_level = kMaxChambersPerLevel + 1; }));
  EXPECT_TRUE(bad([&](LayoutSpec& l) { l.chamber_radius_min = nan; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.chamber_radius_max = 5.0; }));  // below min
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.tunnel_radius_max = 5.0; }));   // > chamber min / 2
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.tunnel_radius_min = 0.0; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.levels = 6; }));  // 40 m levels, 44 m chambers
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.tunnel_winding = -0.1; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.extra_connections_percent = 101; }));
  EXPECT_TRUE(bad([](LayoutSpec& l) { l.shafts_per_level = 81; }));
  EXPECT_FALSE(bad([](LayoutSpec&) {}));
}

}  // namespace
}  // namespace cave
