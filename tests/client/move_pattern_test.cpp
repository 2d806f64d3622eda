// MovePattern (client/move_pattern.h): deterministic from its seed, starts at spawn,
// stays inside the bounds, and each pattern moves as documented.
#include "client/move_pattern.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace cave {
namespace {

const glm::dvec3 kLo(-100, -20, -100), kHi(100, 20, 100), kSpawn(10, 5, -10);

bool Inside(const glm::dvec3& p) {
  return p.x >= kLo.x && p.x <= kHi.x && p.y >= kLo.y && p.y <= kHi.y && p.z >= kLo.z &&
         p.z <= kHi.z;
}

TEST(MovePatternTest, ParsesItsNames) {
  for (MovePatternKind k :
       {MovePatternKind::kWalk, MovePatternKind::kRandom, MovePatternKind::kHotspot}) {
    EXPECT_EQ(ParseMovePattern(MovePatternName(k)), k);
  }
  EXPECT_FALSE(ParseMovePattern("fly"));
}

TEST(MovePatternTest, SameSeedSamePathOtherSeedOtherPath) {
  MovePattern a(MovePatternKind::kWalk, 5, kSpawn, kLo, kHi);
  MovePattern b(MovePatternKind::kWalk, 5, kSpawn, kLo, kHi);
  MovePattern c(MovePatternKind::kWalk, 6, kSpawn, kLo, kHi);
  EXPECT_EQ(a.position(), kSpawn);
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const glm::dvec3 pa = a.Step(0.5), pb = b.Step(0.5), pc = c.Step(0.5);
    EXPECT_EQ(pa, pb);
    differs |= pa != pc;
  }
  EXPECT_TRUE(differs);
}

TEST(MovePatternTest, WalkMovesAtWalkingSpeedAndBouncesOffTheBounds) {
  // A small box: the walk hits its walls many times in 2000 steps.
  const glm::dvec3 lo(-5, -2, -5), hi(5, 2, 5);
  MovePattern walk(MovePatternKind::kWalk, 1, glm::dvec3(0), lo, hi);
  glm::dvec3 prev = walk.position();
  for (int i = 0; i < 2000; ++i) {
    const glm::dvec3 p = walk.Step(0.5);
    ASSERT_TRUE(glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi))) << i;
    // At most speed * dt times the longest direction vector (|(cos, climb, sin)|).
    EXPECT_LE(glm::distance(p, prev), kWalkSpeed * 0.5 * std::sqrt(1 + 0.3 * 0.3) + 1e-9);
    prev = p;
  }
}

TEST(MovePatternTest, JumpsStayNearSpawnAndInsideTheBounds) {
  MovePattern hot(MovePatternKind::kHotspot, 2, kSpawn, kLo, kHi);
  MovePattern far(MovePatternKind::kRandom, 2, kSpawn, kLo, kHi);
  double widest = 0;
  for (int i = 0; i < 500; ++i) {
    const glm::dvec3 h = hot.Step(0.5), r = far.Step(0.5);
    EXPECT_TRUE(Inside(h) && Inside(r));
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(h[a] - kSpawn[a]), kHotspotReach);
    widest = std::max(widest, std::abs(r.x - kSpawn.x));
  }
  // `random` goes far beyond the hotspot (and is clipped at the box's x walls).
  EXPECT_GT(widest, 4 * kHotspotReach);
}

TEST(MovePatternTest, ASpawnOutsideTheBoundsIsClamped) {
  MovePattern m(MovePatternKind::kWalk, 1, glm::dvec3(500, 0, 0), kLo, kHi);
  EXPECT_EQ(m.position(), glm::dvec3(kHi.x, 0, 0));
}

}  // namespace
}  // namespace cave
