#include "common/world/world_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <variant>
#include <vector>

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

// The point rule at a voxel centre is the voxel rule, bit for bit, at level 0 and at a
// coarser level (whose speleothems and cores the same boxes cross); off the lattice it
// is still defined, and non-finite points are the outside (stone).
TEST(WorldField, PointRuleAtVoxelCentresIsTheVoxelRule) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  WorldField::PointScratch scratch;  // handed from level to level
  for (int level : {0, 1}) {
    const WorldField& f = field.AtLevel(level);
    const glm::ivec3 lo = glm::ivec3(-6, -6, -6) >> level, hi = glm::ivec3(50, 30, 36) >> level;
    size_t differences = 0, stone = 0, total = 0;
    std::vector<glm::dvec3> centres;
    std::vector<uint8_t> expected;
    for (int z = lo.z; z < hi.z; ++z)
      for (int y = lo.y; y < hi.y; ++y)
        for (int x = lo.x; x < hi.x; ++x) {
          const glm::ivec3 v(x, y, z);
          const bool s = f.IsStone(v);
          differences += f.IsStoneAtLattice(glm::dvec3(v) + 0.5) != s;
          centres.push_back(glm::dvec3(v) + 0.5);
          expected.push_back(s);
          stone += s;
          ++total;
        }
    std::vector<uint8_t> batch(centres.size());
    f.IsStoneAtLattice(centres.data(), centres.size(), batch.data(), &scratch);
    EXPECT_EQ(batch, expected) << "level " << level;
    EXPECT_EQ(differences, 0u) << "level " << level;
    EXPECT_GT(stone, total / 10) << "level " << level;
    EXPECT_LT(stone, total - total / 50) << "level " << level;
  }
  EXPECT_TRUE(field.IsStoneAtLattice(glm::dvec3(std::nan(""), 0.0, 0.0)));
  EXPECT_TRUE(field.IsStoneAtLattice(glm::dvec3(0.0, 1e300, 0.0)));
}

// Off the lattice the batch is the one-point rule too: pseudo-random points (several per
// voxel, many in the chambers' shells where the noise decides, some beyond the world's
// voxel range), in one batch and again in another order with the same scratch.
TEST(WorldField, PointBatchIsTheOnePointRule) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  Prng prng(99);
  std::vector<glm::dvec3> points;
  for (int i = 0; i < 60000; ++i)
    points.push_back(glm::dvec3(-2.0 + 52.0 * prng.Uniform01(), -2.0 + 28.0 * prng.Uniform01(),
                                -2.0 + 36.0 * prng.Uniform01()));
  // Spread wide too: far more 8^3-voxel cells than the scratch has entries, so points of
  // colliding cells meet in one call.
  for (int i = 0; i < 20000; ++i)
    points.push_back(glm::dvec3(-300.0 + 700.0 * prng.Uniform01(),
                                -300.0 + 700.0 * prng.Uniform01(),
                                -300.0 + 700.0 * prng.Uniform01()));
  points.push_back(glm::dvec3(0.0, -1e300, 0.0));
  points.push_back(glm::dvec3(std::nan(""), 0.0, 0.0));
  points.push_back(glm::dvec3(0.0, 0.0, std::numeric_limits<double>::infinity()));
  std::vector<uint8_t> expected;
  for (const glm::dvec3& p : points) expected.push_back(field.IsStoneAtLattice(p));
  WorldField::PointScratch scratch;
  std::vector<uint8_t> batch(points.size());
  field.IsStoneAtLattice(points.data(), points.size(), batch.data(), &scratch);
  EXPECT_EQ(batch, expected);
  std::vector<glm::dvec3> reversed(points.rbegin(), points.rend());
  field.IsStoneAtLattice(reversed.data(), reversed.size(), batch.data(), &scratch);
  EXPECT_EQ(std::vector<uint8_t>(batch.rbegin(), batch.rend()), expected);
  // Near the chambers (the first 60000) both materials are common.
  const size_t stone =
      static_cast<size_t>(std::count(expected.begin(), expected.begin() + 60000, 1));
  EXPECT_GT(stone, 6000u);
  EXPECT_LT(stone, 54000u);
}

// A scratch filled by one field and then used by another field made at the same address
// (a std::optional re-emplaced) of a different world answers for the new field: it
// tells fields apart by identity, not by address.
TEST(WorldField, PointScratchTellsAFieldAtAReusedAddressApart) {
  WorldSpec moved = TwoChamberSpec();
  // The first chamber (a sphere) moved and grown.
  Sphere& sphere = std::get<Sphere>(moved.primitives.at(0).shape);
  sphere.center += glm::dvec3(1.75, 0.0, -1.25);
  sphere.radius += 1.0;
  const World first = MustBuild(TwoChamberSpec()), second = MustBuild(moved);
  std::vector<glm::dvec3> points;
  for (int z = 0; z < 32; ++z)
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 48; ++x) points.push_back(glm::dvec3(x, y, z) + 0.5);
  WorldField::PointScratch scratch;
  std::optional<WorldField> field;
  field.emplace(first);
  const void* address = &*field;
  std::vector<uint8_t> a(points.size()), b(points.size());
  field->IsStoneAtLattice(points.data(), points.size(), a.data(), &scratch);
  field.reset();
  field.emplace(second);
  ASSERT_EQ(static_cast<const void*>(&*field), address);
  field->IsStoneAtLattice(points.data(), points.size(), b.data(), &scratch);
  size_t differences = 0, changed = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    differences += b[i] != field->IsStoneAtLattice(points[i]);
    changed += a[i] != b[i];
  }
  EXPECT_EQ(differences, 0u);
  EXPECT_GT(changed, points.size() / 50);  // the worlds differ where it is asked
}

TEST(WorldField, RockAndChamberCoresCostNoNoise) {
  WorldSpec spec = TwoChamberSpec();
  spec.speleothems.reset();
  // A big chamber with a wide air core: 60 m radius, the inner 36 m certainly air, so
  // that whole 16 m bricks (brick_cache.h) fit in the core.
  spec.primitives.push_back({Sphere{glm::dvec3(100.0, 0.0, 0.0), 60.0}, 0.6, true, 3});
  const World world = MustBuild(spec);
  const WorldField field(world);
  VoxelGrid grid;
  ClassifyStats rock;
  field.Classify(glm::ivec3(0, 200, 0), glm::ivec3(32), &grid, &rock);  // far above: rock
  EXPECT_EQ(rock.noise_samples, 0u);
  EXPECT_EQ(rock.voxel_samples, 0u);
  EXPECT_EQ(grid.CountStone(), grid.size());
  ClassifyStats core;
  field.Classify(glm::ivec3(192, -32, -32), glm::ivec3(32), &grid, &core);  // the core
  EXPECT_EQ(core.noise_samples, 0u);
  EXPECT_EQ(grid.CountStone(), 0u);
  ClassifyStats wall;
  field.Classify(glm::ivec3(96, -16, -16), glm::ivec3(32), &grid, &wall);  // across the wall
  EXPECT_GT(wall.noise_samples, 0u);
  EXPECT_LT(wall.voxel_samples, wall.classified_voxels);  // still, blocks were decided
}

TEST(WorldField, CachedBricksGiveTheSameClassificationAndAreClassifiedOnce) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  const glm::ivec3 lo(-21, -13, -7), size(74, 50, 61);
  VoxelGrid first, second;
  ClassifyStats a, b;
  field.Classify(lo, size, &first, &a);
  field.Classify(lo, size, &second, &b);
  EXPECT_EQ(first, second);
  EXPECT_GT(a.classified_voxels, 0u);
  EXPECT_EQ(b.classified_voxels, 0u);  // every brick came from the cache
  EXPECT_EQ(b.noise_samples, 0u);
  // A field with no cache budget recomputes, and agrees.
  const WorldField uncached(world, 0);
  VoxelGrid third;
  ClassifyStats c;
  uncached.Classify(lo, size, &third, &c);
  EXPECT_EQ(first, third);
  EXPECT_EQ(c.classified_voxels, a.classified_voxels);
  // Boxes at every offset to the bricks and wider than a word: the same bits as the
  // bricks themselves.
  std::map<std::tuple<int, int, int>, RawBrick> bricks;
  for (int trial = 0; trial < 16; ++trial) {
    const glm::ivec3 blo(-45 + 11 * trial, 3 - trial, 2 * trial - 20), bsize(60 + 5 * trial, 9, 7);
    VoxelGrid box;
    field.Classify(blo, bsize, &box);
    size_t wrong = 0;
    for (int z = 0; z < bsize.z; ++z)
      for (int y = 0; y < bsize.y; ++y)
        for (int x = 0; x < bsize.x; ++x) {
          const glm::ivec3 v = blo + glm::ivec3(x, y, z);
          const std::tuple<int, int, int> key(v.x >> 5, v.y >> 5, v.z >> 5);
          if (!bricks.count(key)) {
            ClassifyStats unused;
            bricks.emplace(key,
                           field.ClassifyBrick(glm::ivec3(v.x >> 5, v.y >> 5, v.z >> 5), &unused));
          }
          const RawBrick& brick = bricks.at(key);
          wrong += box.Get(x, y, z) != (((brick.Row(v.y & 31, v.z & 31) >> (v.x & 31)) & 1) != 0);
        }
    EXPECT_EQ(wrong, 0u) << "trial " << trial;
  }
  // And voxel by voxel, the reference rule.
  size_t differences = 0;
  for (int z = 0; z < size.z; ++z)
    for (int y = 0; y < size.y; ++y)
      for (int x = 0; x < size.x; ++x) {
        differences += first.Get(x, y, z) != field.IsStone(lo + glm::ivec3(x, y, z));
      }
  EXPECT_EQ(differences, 0u);
}

}  // namespace
}  // namespace cave
