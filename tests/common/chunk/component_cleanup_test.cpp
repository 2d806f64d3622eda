#include "common/chunk/component_cleanup.h"

#include <vector>

#include <gtest/gtest.h>
#include <glm/common.hpp>

namespace cave {
namespace {

TEST(ComponentCleanup, FlipsSmallComponentsAndKeepsLargeOrBorderTouchingOnes) {
  VoxelGrid g(20, 20, 20, false);   // air
  g.FillCube(3, 3, 3, 2, true);     // 2^3 stone blob: extent 2 < 4, flipped
  g.FillCube(10, 10, 10, 4, true);  // 4^3: extent 4, not under 4: kept
  g.FillCube(0, 15, 15, 2, true);   // touches the window border: kept
  CleanupStats stats;
  FlipSmallComponents(&g, true, 4, glm::ivec3(0), glm::ivec3(20), glm::ivec3(0), glm::ivec3(20),
                      &stats);
  EXPECT_FALSE(g.Get(3, 3, 3));
  EXPECT_TRUE(g.Get(10, 10, 10));
  EXPECT_TRUE(g.Get(0, 15, 15));
  EXPECT_EQ(stats.components_flipped, 1u);
  EXPECT_EQ(stats.voxels_flipped, 8u);
  EXPECT_EQ(stats.components_counted, 1u);
}

TEST(ComponentCleanup, AThinLongComponentIsNotSmall) {
  VoxelGrid g(20, 20, 20, true);
  for (int x = 2; x < 12; ++x) g.Set(x, 5, 5, false);  // an air tube 10 long, 1 thick
  FlipSmallComponents(&g, false, 6, glm::ivec3(0), glm::ivec3(20), glm::ivec3(0), glm::ivec3(20),
                      nullptr);
  EXPECT_FALSE(g.Get(5, 5, 5));  // extent 10 on x: stays air
}

TEST(ComponentCleanup, OnlyTheSubWindowIsReadAndWritten) {
  VoxelGrid g(12, 12, 12, true);
  g.Set(6, 6, 6, false);  // a one-voxel pocket inside the window
  g.Set(1, 1, 1, false);  // outside the sub-window [2, 10)^3: untouched
  FlipSmallComponents(&g, false, 3, glm::ivec3(2), glm::ivec3(8), glm::ivec3(2), glm::ivec3(8),
                      nullptr);
  EXPECT_TRUE(g.Get(6, 6, 6));
  EXPECT_FALSE(g.Get(1, 1, 1));
}

TEST(ComponentCleanup, DecidesLikeAGlobalPassFromAWindowOfHalfH) {
  // A component of extent exactly H inside a bigger grid: the window cut H around a
  // voxel of it must agree with the whole-grid answer.
  const int h = 5;
  VoxelGrid whole(40, 40, 40, false);
  for (int i = 0; i < h; ++i) whole.Set(15 + i, 20, 20, true);      // extent 5: kept
  for (int i = 0; i < h - 1; ++i) whole.Set(15 + i, 30, 30, true);  // extent 4: flipped
  VoxelGrid global = whole;
  FlipSmallComponents(&global, true, h, glm::ivec3(0), glm::ivec3(40), glm::ivec3(0),
                      glm::ivec3(40), nullptr);
  for (const glm::ivec3 v :
       {glm::ivec3{15, 20, 20}, glm::ivec3{19, 20, 20}, glm::ivec3{15, 30, 30}}) {
    VoxelGrid local = whole;
    FlipSmallComponents(&local, true, h, v - h, glm::ivec3(2 * h + 1), glm::ivec3(0), glm::ivec3(0),
                        nullptr);
    EXPECT_EQ(local.Get(v.x, v.y, v.z), global.Get(v.x, v.y, v.z)) << v.x << " " << v.y;
  }
  EXPECT_TRUE(global.Get(15, 20, 20));
  EXPECT_FALSE(global.Get(15, 30, 30));
}

}  // namespace
}  // namespace cave

namespace cave {
namespace {

// Reference: label every component with a plain BFS and flip the small interior ones.
VoxelGrid ReferenceFlip(VoxelGrid g, bool material, int extent) {
  const glm::ivec3 n(g.nx(), g.ny(), g.nz());
  VoxelGrid seen(n.x, n.y, n.z, false);
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        if (seen.Get(x, y, z) || g.Get(x, y, z) != material) continue;
        std::vector<glm::ivec3> comp, stack = {{x, y, z}};
        seen.Set(x, y, z, true);
        glm::ivec3 lo(x, y, z), hi(x, y, z);
        bool border = false;
        while (!stack.empty()) {
          const glm::ivec3 v = stack.back();
          stack.pop_back();
          comp.push_back(v);
          lo = glm::min(lo, v);
          hi = glm::max(hi, v);
          border = border || v.x == 0 || v.y == 0 || v.z == 0 || v.x == n.x - 1 || v.y == n.y - 1 ||
                   v.z == n.z - 1;
          for (int a = 0; a < 3; ++a)
            for (int s = -1; s <= 1; s += 2) {
              glm::ivec3 w = v;
              w[a] += s;
              if (!g.InBounds(w.x, w.y, w.z) || seen.Get(w.x, w.y, w.z) ||
                  g.Get(w.x, w.y, w.z) != material)
                continue;
              seen.Set(w.x, w.y, w.z, true);
              stack.push_back(w);
            }
        }
        const glm::ivec3 span = hi - lo + 1;
        if (border || span.x >= extent || span.y >= extent || span.z >= extent) continue;
        for (const glm::ivec3& v : comp) g.Set(v.x, v.y, v.z, !material);
      }
  return g;
}

TEST(ComponentCleanup, MatchesAPlainComponentLabellingOnRandomGrids) {
  uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state >> 33);
  };
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 12 + trial % 9;
    VoxelGrid g(n, n + 1, n + 2, false);
    const uint32_t density = 30 + static_cast<uint32_t>(trial) % 45;
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) g.Set(x, y, z, next() % 100 < density);
    for (bool material : {true, false}) {
      const int extent = 2 + trial % 6;
      VoxelGrid fast = g;
      FlipSmallComponents(&fast, material, extent, glm::ivec3(0),
                          glm::ivec3(g.nx(), g.ny(), g.nz()), glm::ivec3(0), glm::ivec3(0),
                          nullptr);
      EXPECT_TRUE(fast == ReferenceFlip(g, material, extent))
          << "trial " << trial << " material " << material;
    }
  }
}

}  // namespace
}  // namespace cave
