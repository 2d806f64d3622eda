#include "common/chunk/region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>
#include <glm/common.hpp>

namespace cave {
namespace {

// Default world geometry: 0.5 m voxels, 32-voxel (16 m) chunks.
constexpr double kVoxel = 0.5;
constexpr int kChunk = 32;

TEST(Region, BoxRangeFloorsEachCorner) {
  const ChunkRange r = ChunkRangeOfBox({-0.1, 0.0, 15.99}, {16.0, 15.99, 32.5}, kVoxel, kChunk);
  EXPECT_EQ(r.lo, glm::i64vec3(-1, 0, 0));
  EXPECT_EQ(r.hi, glm::i64vec3(1, 0, 2));
  EXPECT_EQ(r.Count(), 3u * 1u * 3u);
}

TEST(Region, BoxKeysAreTheRangeInAscendingKeyOrder) {
  const std::vector<ChunkKey> keys = ChunksOfBox({-20, 0, 0}, {5, 17, 1}, kVoxel, kChunk);
  ASSERT_EQ(keys.size(), 3u * 2u * 1u);  // x -2..0, y 0..1, z 0
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  EXPECT_EQ(keys.front(), (ChunkKey{-2, 0, 0}));
  EXPECT_EQ(keys.back(), (ChunkKey{0, 1, 0}));
}

TEST(Region, InvertedAndHugeRangesCountSafely) {
  EXPECT_EQ(ChunkRangeOfBox({10, 0, 0}, {-10, 0, 0}, kVoxel, kChunk).Count(), 0u);
  const double big = std::numeric_limits<double>::max();
  EXPECT_EQ(ChunkRangeOfBox({-big, -big, -big}, {big, big, big}, kVoxel, kChunk).Count(),
            std::numeric_limits<uint64_t>::max());
}

TEST(Region, SphereKeepsChunksWithinRadiusOfTheCentre) {
  // Centre in the middle of chunk (0, 0, 0), radius 8.6 m: the six face neighbours'
  // nearest points are 8 m away and are kept, the edge neighbours' (8 * sqrt(2) m) and
  // the corner neighbours' (8 * sqrt(3) m) are not.
  const glm::dvec3 c(8, 8, 8);
  const std::vector<ChunkKey> keys = ChunksOfSphere(c, 8.6, kVoxel, kChunk);
  EXPECT_EQ(keys.size(), 7u);
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  const std::set<ChunkKey> set(keys.begin(), keys.end());
  EXPECT_TRUE(set.count({0, 0, 0}) && set.count({1, 0, 0}) && set.count({0, 0, -1}));
  EXPECT_FALSE(set.count({1, 1, 0}));
  // A radius past the corner neighbours' nearest points (8 * sqrt(3) m) takes all 27.
  EXPECT_EQ(ChunksOfSphere(c, 8 * std::sqrt(3.0) + 0.01, kVoxel, kChunk).size(), 27u);
}

TEST(Region, SphereIsASubsetOfItsBoundingBox) {
  const glm::dvec3 c(21.07, 99.34, -189.51);
  const double r = 40;
  const std::vector<ChunkKey> sphere = ChunksOfSphere(c, r, kVoxel, kChunk);
  const std::vector<ChunkKey> box = ChunksOfBox(c - r, c + r, kVoxel, kChunk);
  EXPECT_LT(sphere.size(), box.size());
  EXPECT_TRUE(std::includes(box.begin(), box.end(), sphere.begin(), sphere.end()));
  // Every chunk left out is really farther than r from the centre (brute force check of
  // the nearest AABB point).
  for (const ChunkKey& k : box) {
    const bool kept = std::binary_search(sphere.begin(), sphere.end(), k);
    const glm::dvec3 lo = glm::dvec3(k.x, k.y, k.z) * 16.0, hi = lo + 16.0;
    const glm::dvec3 nearest = glm::clamp(c, lo, hi);
    const glm::dvec3 d = nearest - c;
    EXPECT_EQ(kept, d.x * d.x + d.y * d.y + d.z * d.z <= r * r) << k.ToString();
  }
}

TEST(Region, NearestFirstOrdersByCentreDistanceThenKey) {
  std::vector<ChunkKey> keys = ChunksOfBox({-16, 0, 0}, {16, 0, 0}, kVoxel, kChunk);
  ASSERT_EQ(keys.size(), 3u);
  // Focus at x = 8 (centre of chunk 0): chunk 0 first, then -1 and 1 at 16 m each, tied,
  // so by key order.
  SortNearestFirst(&keys, {8, 8, 8}, kVoxel, kChunk);
  EXPECT_EQ(keys[0], (ChunkKey{0, 0, 0}));
  EXPECT_EQ(keys[1], (ChunkKey{-1, 0, 0}));
  EXPECT_EQ(keys[2], (ChunkKey{1, 0, 0}));
  // The order does not depend on the input order.
  std::vector<ChunkKey> reversed(keys.rbegin(), keys.rend());
  SortNearestFirst(&reversed, {8, 8, 8}, kVoxel, kChunk);
  EXPECT_EQ(reversed, keys);
  EXPECT_DOUBLE_EQ(SquaredDistanceToChunkCentre({1, 0, 0}, {8, 8, 8}, kVoxel, kChunk), 256.0);
}

}  // namespace
}  // namespace cave
