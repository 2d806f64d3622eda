#include "common/world/world_field.h"

#include <gtest/gtest.h>

#include "common/noise/prng.h"
#include "tests/common/chunk/test_worlds.h"

namespace cave {
namespace {

using testing::MustBuild;
using testing::TwoChamberSpec;

TEST(WorldField, BlockDecisionsAgreeWithThePerVoxelRule) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  Prng rng(8);
  for (int trial = 0; trial < 12; ++trial) {
    const glm::ivec3 lo(static_cast<int>(rng.Below(40)) - 10, static_cast<int>(rng.Below(30)) - 10,
                        static_cast<int>(rng.Below(40)) - 10);
    const glm::ivec3 size(5 + static_cast<int>(rng.Below(20)), 5 + static_cast<int>(rng.Below(20)),
                          5 + static_cast<int>(rng.Below(20)));
    VoxelGrid grid;
    ClassifyStats stats;
    field.Classify(lo, size, &grid, &stats);
    size_t differences = 0;
    for (int z = 0; z < size.z; ++z)
      for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
          differences += grid.Get(x, y, z) != field.IsStone(lo + glm::ivec3(x, y, z));
        }
    EXPECT_EQ(differences, 0u) << "trial " << trial;
    EXPECT_EQ(stats.voxels, static_cast<uint64_t>(size.x) * size.y * size.z);
  }
}

TEST(WorldField, RockAndChamberCoresCostNoNoise) {
  WorldSpec spec = TwoChamberSpec();
  spec.speleothems.reset();
  // A big chamber with a wide air core.
  spec.primitives.push_back({Sphere{glm::dvec3(100.0, 0.0, 0.0), 30.0}, 0.6, true, 3});
  const World world = MustBuild(spec);
  const WorldField field(world);
  VoxelGrid grid;
  ClassifyStats rock;
  field.Classify(glm::ivec3(0, 200, 0), glm::ivec3(32), &grid, &rock);  // far above: rock
  EXPECT_EQ(rock.noise_samples, 0u);
  EXPECT_EQ(rock.voxel_samples, 0u);
  EXPECT_EQ(grid.CountStone(), grid.size());
  ClassifyStats core;
  field.Classify(glm::ivec3(184, -16, -16), glm::ivec3(32), &grid, &core);  // the core
  EXPECT_EQ(core.noise_samples, 0u);
  EXPECT_EQ(grid.CountStone(), 0u);
  ClassifyStats wall;
  field.Classify(glm::ivec3(136, -16, -16), glm::ivec3(32), &grid, &wall);  // across the wall
  EXPECT_GT(wall.noise_samples, 0u);
  EXPECT_LT(wall.voxel_samples, grid.size());  // still, blocks were decided from bounds
}

}  // namespace
}  // namespace cave
