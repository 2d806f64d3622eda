// ChunksOfRequest with levels of detail: a policy's cover (mixed levels tiling the
// clipped region, masks those of the cover, nearest first, bounded by the cover's size),
// the explicit keys, the checks on levels and masks, and plain requests unchanged.
#include "common/protocol/region_chunks.h"

#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "common/chunk/region.h"
#include "tests/common/protocol/small_world_info.h"

namespace cave::protocol {
namespace {

// 8 chunks of 16 m per axis in [-64, 64]^3 m, serving levels of detail.
WorldInfo LodWorld() {
  WorldInfo w = test::SmallWorldInfo();
  w.lod_supported = true;
  return w;
}

RegionRequest WholeWorldBox(uint32_t id = 1) {
  RegionRequest r;
  r.request_id = id;
  r.kind = RegionRequest::Kind::kBox;
  r.box_min = glm::dvec3(-64);
  r.box_max = glm::dvec3(63.9);
  return r;
}

// The level-0 chunks a cover chunk stands for.
uint64_t Level0Count(const ChunkKey& k) {
  const uint64_t side = uint64_t{1} << k.level;
  return side * side * side;
}

TEST(RegionChunks, PlainRequestsAreLevelZeroWithMaskZeroInTheOldOrder) {
  RegionRequest r = WholeWorldBox();
  r.focus = glm::dvec3(10, -20, 5);
  const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
  ASSERT_TRUE(got.ok()) << got.message;
  std::vector<ChunkKey> expected = ChunksOfBox(r.box_min, r.box_max, 0.5, 32);
  SortNearestFirst(&expected, *r.focus, 0.5, 32);
  EXPECT_EQ(got.Keys(), expected);
  for (const CoverChunk& c : got.chunks) EXPECT_EQ(c.coarser_mask, 0u) << c.key.ToString();
}

TEST(RegionChunks, APolicyGivesABalancedCoverOfMixedLevelsWithItsMasks) {
  RegionRequest r = WholeWorldBox();  // the level-0 chunks -4..3 per axis
  r.focus = glm::dvec3(-60, -60, -60);
  r.lod = std::vector<double>{20, 50};
  const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
  ASSERT_TRUE(got.ok()) << got.message;

  // It tiles the box's 8^3 level-0 chunks exactly, with levels 0, 1 and 2.
  const ChunkRange box = ChunkRangeOfBox(r.box_min, r.box_max, 0.5, 32);
  ASSERT_EQ(box.Count(), 512u);
  std::set<int> levels;
  uint64_t covered = 0;
  std::set<ChunkKey> level0;
  for (const CoverChunk& c : got.chunks) {
    levels.insert(c.key.level);
    covered += Level0Count(c.key);
    const int side = 1 << c.key.level;
    for (int x = 0; x < side; ++x)
      for (int y = 0; y < side; ++y)
        for (int z = 0; z < side; ++z) {
          const ChunkKey k(c.key.x * side + x, c.key.y * side + y, c.key.z * side + z);
          for (int a : {k.x, k.y, k.z}) {
            EXPECT_GE(a, -4);
            EXPECT_LE(a, 3);
          }
          EXPECT_TRUE(level0.insert(k).second) << "overlap at " << k.ToString();
        }
  }
  EXPECT_EQ(covered, box.Count());
  EXPECT_EQ(level0.size(), box.Count());
  EXPECT_EQ(levels, (std::set<int>{0, 1, 2}));
  EXPECT_LT(got.chunks.size(), box.Count() / 2);

  // The masks are the cover's own (CoverOfKeys recomputes them from the keys alone) and
  // some are set.
  const Expected<std::vector<CoverChunk>> again = CoverOfKeys(got.Keys());
  ASSERT_TRUE(again) << again.error();
  EXPECT_EQ(*again, got.chunks);
  EXPECT_TRUE(std::any_of(got.chunks.begin(), got.chunks.end(),
                          [](const CoverChunk& c) { return c.coarser_mask != 0; }));

  // Nearest first to the focus, by each chunk's centre at its level.
  for (size_t i = 1; i < got.chunks.size(); ++i) {
    EXPECT_LE(SquaredDistanceToChunkCentre(got.chunks[i - 1].key, got.focus, 0.5, 32),
              SquaredDistanceToChunkCentre(got.chunks[i].key, got.focus, 0.5, 32));
  }
  EXPECT_EQ(got.focus, *r.focus);
}

TEST(RegionChunks, ACoverIsClippedToTheWorld) {
  RegionRequest r = WholeWorldBox();
  r.box_max = glm::dvec3(150);  // past the world's edge, within its reach
  r.lod = std::vector<double>{20, 50};
  const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
  ASSERT_TRUE(got.ok()) << got.message;
  // The level-0 chunks meeting the world's closed bounds: -4..4 per axis.
  uint64_t covered = 0;
  for (const CoverChunk& c : got.chunks) {
    covered += Level0Count(c.key);
    const int side = 1 << c.key.level;
    for (int a = 0; a < 3; ++a) {
      const int lo = glm::ivec3(c.key.x, c.key.y, c.key.z)[a] * side;
      EXPECT_GE(lo, -4) << c.key.ToString();
      EXPECT_LE(lo + side - 1, 4) << c.key.ToString();
    }
  }
  EXPECT_EQ(covered, 729u);
}

TEST(RegionChunks, TheCoverIsBoundedByItsOwnSizeNotTheRegions) {
  RegionRequest r = WholeWorldBox();
  r.focus = glm::dvec3(-60);
  r.lod = std::vector<double>{1, 2};  // level 2 almost everywhere: a few dozen chunks
  const RegionChunks fits = ChunksOfRequest(r, LodWorld(), 100);
  ASSERT_TRUE(fits.ok()) << fits.message;
  EXPECT_LE(fits.chunks.size(), 100u);
  // The plain request of the same box is over that limit.
  RegionRequest plain = r;
  plain.lod.reset();
  EXPECT_EQ(ChunksOfRequest(plain, LodWorld(), 100).error, ErrorCode::kTooManyChunks);
  // And a cover over the limit is refused.
  const RegionChunks over = ChunksOfRequest(r, LodWorld(), fits.chunks.size() - 1);
  EXPECT_EQ(over.error, ErrorCode::kTooManyChunks) << over.message;
}

TEST(RegionChunks, ASphereWithAPolicyIsCoveredOverItsBoundingBox) {
  RegionRequest r;
  r.request_id = 1;
  r.kind = RegionRequest::Kind::kSphere;
  r.centre = glm::dvec3(0);
  r.radius = 20;
  r.lod = std::vector<double>{10};
  const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
  ASSERT_TRUE(got.ok()) << got.message;
  uint64_t covered = 0;
  for (const CoverChunk& c : got.chunks) covered += Level0Count(c.key);
  // [-20, 20] m meets the chunks -2..1 on every axis.
  EXPECT_EQ(covered, 64u);
  EXPECT_EQ(got.focus, glm::dvec3(0));
}

TEST(RegionChunks, LevelsNeedAWorldThatServesThem) {
  RegionRequest r = WholeWorldBox();
  r.lod = std::vector<double>{20};
  const RegionChunks got = ChunksOfRequest(r, test::SmallWorldInfo(), 4096);
  EXPECT_EQ(got.error, ErrorCode::kBadRegion);
  EXPECT_NE(got.message.find("levels of detail"), std::string::npos) << got.message;
  RegionRequest keys;
  keys.request_id = 1;
  keys.kind = RegionRequest::Kind::kNone;
  keys.keys = {{0, 0, 0}};
  EXPECT_EQ(ChunksOfRequest(keys, test::SmallWorldInfo(), 4096).error, ErrorCode::kBadRegion);
}

TEST(RegionChunks, BadPoliciesAreBadRegions) {
  for (const std::vector<double>& starts :
       {std::vector<double>{20, 10}, std::vector<double>{0}, std::vector<double>{-1},
        std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    RegionRequest r = WholeWorldBox();
    r.lod = starts;
    const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
    EXPECT_EQ(got.error, ErrorCode::kBadRegion) << starts.size() << ": " << got.message;
  }
}

TEST(RegionChunks, ExplicitKeysAreTheirOwnCover) {
  // One level-1 chunk and the eight level-0 chunks of the level-1 cell next to it on +x:
  // a valid cover of two level-1 cells.
  RegionRequest r;
  r.request_id = 1;
  r.kind = RegionRequest::Kind::kNone;
  r.keys.push_back({0, 0, 0, 1});
  for (int i = 0; i < 8; ++i) r.keys.push_back({2 + (i & 1), (i >> 1) & 1, i >> 2});
  const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
  ASSERT_TRUE(got.ok()) << got.message;
  ASSERT_EQ(got.chunks.size(), 9u);
  std::map<ChunkKey, uint32_t> masks;
  for (const CoverChunk& c : got.chunks) masks[c.key] = c.coarser_mask;
  EXPECT_EQ(masks.count(ChunkKey(0, 0, 0, 1)), 1u);
  EXPECT_EQ(masks[ChunkKey(0, 0, 0, 1)], 0u);  // nothing coarser beside it
  // (2, 1, 0) touches the level-1 chunk's cell (1, 0, 0) at level 0: its -x neighbour.
  EXPECT_NE(masks[ChunkKey(2, 1, 0)] & (1u << NeighbourBit({-1, 0, 0})), 0u);
  // (3, 1, 1) is two cells away from it: no coarser neighbour.
  EXPECT_EQ(masks[ChunkKey(3, 1, 1)], 0u);
  // Default focus: the centre of the keys' box, [0, 64] x [0, 32] x [0, 32] m.
  EXPECT_EQ(got.focus, glm::dvec3(32, 16, 16));
}

TEST(RegionChunks, ExplicitKeysAreChecked) {
  RegionRequest base;
  base.request_id = 1;
  base.kind = RegionRequest::Kind::kNone;
  base.keys = {{0, 0, 0}, {1, 0, 0}};
  ASSERT_TRUE(ChunksOfRequest(base, LodWorld(), 4096).ok());

  auto expect = [&](RegionRequest r, ErrorCode code, const std::string& why) {
    const RegionChunks got = ChunksOfRequest(r, LodWorld(), 4096);
    EXPECT_EQ(got.error, code) << why << ": " << got.message;
  };
  RegionRequest r = base;
  r.keys.push_back({0, 0, 0, kMaxLevel + 1});
  expect(r, ErrorCode::kBadRegion, "a level above the maximum");
  r = base;
  r.keys.push_back({0, 0, 0, 1});
  expect(r, ErrorCode::kBadRegion, "overlapping keys");
  r = base;
  r.keys.push_back({1, 0, 0});
  expect(r, ErrorCode::kBadRegion, "a repeated key");
  r = base;
  r.keys.push_back({-1, 0, 0, 2});  // level-0 x [-4, 0): touches (0, 0, 0), two levels apart
  expect(r, ErrorCode::kBadRegion, "unbalanced");
  r = base;
  r.keys.push_back({12, 0, 0});  // [192, 208] m: past the reach, [-192, 192]
  expect(r, ErrorCode::kBadRegion, "out of reach");
  r = base;
  r.kind = RegionRequest::Kind::kBox;
  expect(r, ErrorCode::kBadRegion, "keys with a box");
  r = base;
  r.lod = std::vector<double>{10};
  expect(r, ErrorCode::kBadRegion, "keys with a policy");
  r = base;
  EXPECT_EQ(ChunksOfRequest(r, LodWorld(), 1).error, ErrorCode::kTooManyChunks);
}

TEST(RegionChunks, HeldEntriesWithBadLevelsOrMasksAreBadRegions) {
  RegionRequest r = WholeWorldBox();
  r.held = {{{0, 0, 0, 1}, 5, kAllNeighbours}};
  ASSERT_TRUE(ChunksOfRequest(r, LodWorld(), 4096).ok());
  r.held = {{{0, 0, 0, 1}, 5, kAllNeighbours + 1}};
  EXPECT_EQ(ChunksOfRequest(r, LodWorld(), 4096).error, ErrorCode::kBadRegion);
  r.held = {{{0, 0, 0, kMaxLevel + 1}, 5, 0}};
  const RegionChunks level = ChunksOfRequest(r, LodWorld(), 4096);
  EXPECT_EQ(level.error, ErrorCode::kBadRegion);
  EXPECT_NE(level.message.find("level above"), std::string::npos) << level.message;
}

}  // namespace
}  // namespace cave::protocol
