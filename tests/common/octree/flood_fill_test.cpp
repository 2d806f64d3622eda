// Connectivity checks on a plain voxel grid, independent of the octree (issue
// "Foundation", must prove: connectivity).
#include "common/octree/flood_fill.h"

#include <array>
#include <deque>
#include <vector>

#include <gtest/gtest.h>

#include "common/noise/prng.h"
#include "common/octree/octree_builder.h"
#include "common/octree/voxel_grid.h"

namespace cave {
namespace {

// Plain 6-connected BFS over voxels of material `stone`, from `seeds`; voxels outside
// the grid are stone and, when `from_outside`, every border stone voxel is a seed.
VoxelGrid Reach(const VoxelGrid& g, bool stone, bool from_outside, std::vector<glm::ivec3> seeds) {
  VoxelGrid seen(g.nx(), g.ny(), g.nz(), false);
  std::deque<glm::ivec3> q;
  auto push = [&](glm::ivec3 v) {
    if (!g.InBounds(v.x, v.y, v.z) || seen.Get(v.x, v.y, v.z) || g.Get(v.x, v.y, v.z) != stone)
      return;
    seen.Set(v.x, v.y, v.z, true);
    q.push_back(v);
  };
  if (from_outside) {
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x)
          if (x == 0 || y == 0 || z == 0 || x == g.nx() - 1 || y == g.ny() - 1 || z == g.nz() - 1)
            push({x, y, z});
  }
  for (auto s : seeds) push(s);
  static const std::array<glm::ivec3, 6> kSteps = {
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  while (!q.empty()) {
    const glm::ivec3 v = q.front();
    q.pop_front();
    for (const auto& s : kSteps) push(v + s);
  }
  return seen;
}

struct Result {
  VoxelGrid final_grid;
  OctreeBuildStats build;
  FloodFillStats fill;
};

Result RunPipeline(const VoxelGrid& raw, glm::ivec3 air_seed) {
  Result r;
  const int depth = 1 + __builtin_ctz(static_cast<unsigned>(raw.nx()));
  Octree tree = BuildOctree(
      depth, [&](int x, int y, int z) { return raw.Get(x, y, z); }, true, &r.build);
  r.fill = FloodFillAir(&tree, NearestAirLeaf(tree, air_seed));
  r.final_grid = Rasterize(tree);
  return r;
}

TEST(FloodFill, RemovesExactlyTheKnownFloatingRockAndAirPocket) {
  // A 16^3 box cave: stone walls 5 thick around the air [5, 11)^3; a 2x2x2 floating
  // rock in the air, and a 2x2x2 air pocket sealed inside the x < 5 wall.
  VoxelGrid raw(16, 16, 16, true);
  raw.FillCube(5, 5, 5, 6, false);
  raw.FillCube(7, 7, 7, 2, true);
  raw.FillCube(1, 6, 6, 2, false);
  const Result r = RunPipeline(raw, {5, 5, 5});
  EXPECT_EQ(r.build.floating_rock_voxels_removed, 8u);
  EXPECT_TRUE(r.fill.seeded);
  EXPECT_EQ(r.fill.air_pocket_voxels_filled, 8u);
  VoxelGrid expected(16, 16, 16, true);
  expected.FillCube(5, 5, 5, 6, false);
  EXPECT_TRUE(r.final_grid == expected);
  // The samples never exceed the voxel count, and the fill sampled less than all of
  // them (the rock inside was never looked at).
  EXPECT_LT(r.build.samples, 4096u);
  EXPECT_EQ(r.build.samples + r.build.diagnostic_samples, 4096u);
}

TEST(FloodFill, FinalClassificationIsConnectedOnRandomGrids) {
  Prng rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    VoxelGrid raw(16, 16, 16, false);
    for (int z = 0; z < 16; ++z)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) raw.Set(x, y, z, rng.Below(100) < 45);
    raw.FillCube(6, 6, 6, 3, false);  // make sure the seed region is air
    const Result r = RunPipeline(raw, {7, 7, 7});
    ASSERT_TRUE(r.fill.seeded);
    const VoxelGrid& g = r.final_grid;
    // Every stone voxel is 6-connected to the outside; every air voxel to the seed.
    const VoxelGrid stone_reach = Reach(g, true, true, {});
    const VoxelGrid air_reach = Reach(g, false, false, {{7, 7, 7}});
    EXPECT_EQ(stone_reach.CountStone(), g.CountStone()) << "trial " << trial;
    EXPECT_EQ(air_reach.CountStone(), g.size() - g.CountStone()) << "trial " << trial;
    // And exactly the raw stone reachable from outside minus nothing else was kept:
    // the kept stone is the raw stone connected to the outside, plus filled pockets.
    const VoxelGrid raw_stone_reach = Reach(raw, true, true, {});
    EXPECT_EQ(raw.CountStone() - raw_stone_reach.CountStone(),
              r.build.floating_rock_voxels_removed);
    EXPECT_EQ(g.CountStone(), raw_stone_reach.CountStone() + r.fill.air_pocket_voxels_filled);
  }
}

TEST(FloodFill, ConnectivityCheckCatchesABrokenClassification) {
  // The checker itself must fail on a grid with a floating rock left in it.
  VoxelGrid g(8, 8, 8, true);
  g.FillCube(2, 2, 2, 4, false);
  g.Set(3, 3, 3, true);  // floating
  EXPECT_NE(Reach(g, true, true, {}).CountStone(), g.CountStone());
}

TEST(FloodFill, NoAirMeansNoCave) {
  VoxelGrid raw(8, 8, 8, true);
  const Result r = RunPipeline(raw, {4, 4, 4});
  EXPECT_FALSE(r.fill.seeded);
}

}  // namespace
}  // namespace cave
