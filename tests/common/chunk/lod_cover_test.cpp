#include "common/chunk/lod_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

namespace cave {

// Readable failures (gtest finds this by argument-dependent look-up; internal linkage).
static void PrintTo(const CoverChunk& c, std::ostream* os) {
  *os << c.key.ToString() << " mask " << c.coarser_mask;
}

namespace {

// Default world geometry: 0.5 m voxels, 32-voxel (16 m) chunks.
constexpr double kVoxel = 0.5;
constexpr int kChunk = 32;
constexpr double kSide0 = kVoxel * kChunk;
constexpr uint64_t kBig = uint64_t{1} << 20;

// The checks below recompute every property from the boxes, independently of
// lod_cover.cpp: a chunk is the half-open box [lo, hi) of level-0 chunk positions.
struct Box {
  glm::i64vec3 lo, hi;
};

Box BoxOf(const ChunkKey& k) {
  const int64_t n = int64_t{1} << k.level;
  const glm::i64vec3 lo = glm::i64vec3(k.x, k.y, k.z) * n;
  return {lo, lo + n};
}

// Closed boxes meet: a face, an edge, a corner or more in common.
bool Touch(const Box& a, const Box& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.lo[i] > b.hi[i] || b.lo[i] > a.hi[i]) return false;
  }
  return true;
}

bool Overlap(const Box& a, const Box& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.lo[i] >= b.hi[i] || b.lo[i] >= a.hi[i]) return false;
  }
  return true;
}

bool Contains(const Box& outer, const Box& inner) {
  for (int i = 0; i < 3; ++i) {
    if (inner.lo[i] < outer.lo[i] || inner.hi[i] > outer.hi[i]) return false;
  }
  return true;
}

bool InsideRange(const Box& b, const ChunkRange& r) {
  for (int i = 0; i < 3; ++i) {
    if (b.lo[i] < r.lo[i] || b.hi[i] > r.hi[i] + 1) return false;
  }
  return true;
}

// Distance in metres from p to the nearest point of the box.
double Distance(const Box& b, const glm::dvec3& p) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double lo = b.lo[i] * kSide0, hi = b.hi[i] * kSide0;
    const double d = std::max({lo - p[i], 0.0, p[i] - hi});
    d2 += d * d;
  }
  return std::sqrt(d2);
}

double CentreDistance2(const Box& b, const glm::dvec3& p) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double c = (b.lo[i] + b.hi[i]) * 0.5 * kSide0 - p[i];
    d2 += c * c;
  }
  return d2;
}

ChunkKey ParentOf(const ChunkKey& k) {
  auto half = [](int32_t v) { return static_cast<int32_t>(std::floor(v / 2.0)); };
  return {half(k.x), half(k.y), half(k.z), k.level + 1};
}

// Each check returns its first problem, or "" (so a failure prints what is wrong).
std::string TilingProblem(const ChunkRange& r, const std::vector<CoverChunk>& cover) {
  uint64_t volume = 0;
  for (size_t i = 0; i < cover.size(); ++i) {
    const Box a = BoxOf(cover[i].key);
    if (!InsideRange(a, r)) return cover[i].key.ToString() + " leaves the range";
    volume += uint64_t{1} << (3 * cover[i].key.level);
    for (size_t j = i + 1; j < cover.size(); ++j) {
      if (Overlap(a, BoxOf(cover[j].key))) {
        return cover[i].key.ToString() + " overlaps " + cover[j].key.ToString();
      }
    }
  }
  // No overlap, all inside, and the volumes sum to the range's: an exact tiling.
  if (volume != r.Count()) {
    return "volume " + std::to_string(volume) + " != " + std::to_string(r.Count());
  }
  return "";
}

std::string BalanceProblem(const std::vector<CoverChunk>& cover) {
  for (const CoverChunk& a : cover) {
    for (const CoverChunk& b : cover) {
      if (std::abs(a.key.level - b.key.level) > 1 && Touch(BoxOf(a.key), BoxOf(b.key))) {
        return a.key.ToString() + " touches " + b.key.ToString();
      }
    }
  }
  return "";
}

// No chunk is coarser than the policy allows.
std::string LevelProblem(const LodPolicy& p, const std::vector<CoverChunk>& cover) {
  for (const CoverChunk& c : cover) {
    const int l = c.key.level;
    if (l < 0 || l > static_cast<int>(p.level_start.size())) {
      return c.key.ToString() + " has a level the policy does not have";
    }
    if (l >= 1 && !(Distance(BoxOf(c.key), p.focus) >= p.level_start[l - 1])) {
      return c.key.ToString() + " is nearer than its level's start";
    }
  }
  return "";
}

// A chunk whose parent the policy would allow is fine only because merging would break
// the balance: some chunk touching (or inside) the parent is finer than the chunk.
// Returns the problem, and counts in *forced the chunks kept fine by the balance.
std::string MinimalityProblem(const ChunkRange& r, const LodPolicy& p,
                              const std::vector<CoverChunk>& cover, int* forced) {
  *forced = 0;
  for (const CoverChunk& c : cover) {
    const int l = c.key.level;
    if (l >= static_cast<int>(p.level_start.size())) continue;
    const Box parent = BoxOf(ParentOf(c.key));
    if (!InsideRange(parent, r) || !(Distance(parent, p.focus) >= p.level_start[l])) continue;
    ++*forced;
    const bool finer_nearby = std::any_of(cover.begin(), cover.end(), [&](const CoverChunk& o) {
      return o.key.level < l && Touch(parent, BoxOf(o.key));
    });
    if (!finer_nearby) return c.key.ToString() + " could merge into its parent";
  }
  return "";
}

std::string OrderProblem(const glm::dvec3& focus, const std::vector<CoverChunk>& cover) {
  for (size_t i = 1; i < cover.size(); ++i) {
    const auto a =
        std::make_tuple(CentreDistance2(BoxOf(cover[i - 1].key), focus), cover[i - 1].key);
    const auto b = std::make_tuple(CentreDistance2(BoxOf(cover[i].key), focus), cover[i].key);
    if (!(a < b)) return cover[i - 1].key.ToString() + " before " + cover[i].key.ToString();
  }
  return "";
}

// The masks recomputed from the boxes: bit d set iff a chunk one level coarser contains
// the same-level cell key + d.
std::string MaskProblem(const std::vector<CoverChunk>& cover) {
  for (const CoverChunk& a : cover) {
    uint32_t mask = 0;
    for (const CoverChunk& b : cover) {
      if (b.key.level != a.key.level + 1 || !Touch(BoxOf(a.key), BoxOf(b.key))) continue;
      for (int bit = 0; bit < 26; ++bit) {
        const glm::ivec3 d = NeighbourDirection(bit);
        const ChunkKey n(a.key.x + d.x, a.key.y + d.y, a.key.z + d.z, a.key.level);
        if (Contains(BoxOf(b.key), BoxOf(n))) mask |= 1u << bit;
      }
    }
    if (mask != a.coarser_mask) {
      return a.key.ToString() + " has mask " + std::to_string(a.coarser_mask) + ", expected " +
             std::to_string(mask);
    }
  }
  return "";
}

uint32_t Bits(const std::vector<glm::ivec3>& directions) {
  uint32_t mask = 0;
  for (const glm::ivec3& d : directions) mask |= 1u << NeighbourBit(d);
  return mask;
}

// The bits of the directions (dx, dy, dz) with dx fixed and dy, dz in the given sets.
uint32_t Bits(int dx, const std::vector<int>& dys, const std::vector<int>& dzs) {
  std::vector<glm::ivec3> directions;
  for (int dy : dys)
    for (int dz : dzs) directions.emplace_back(dx, dy, dz);
  return Bits(directions);
}

ChunkRange Range(glm::i64vec3 lo, glm::i64vec3 hi) {
  return ChunkRange{lo, hi};
}

TEST(LodCover, NeighbourBitsNumberTheTwentySixDirections) {
  std::set<int> bits;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const glm::ivec3 d(dx, dy, dz);
        if (d == glm::ivec3(0)) continue;
        const int bit = NeighbourBit(d);
        EXPECT_GE(bit, 0);
        EXPECT_LT(bit, 26);
        EXPECT_EQ(NeighbourDirection(bit), d);
        bits.insert(bit);
      }
  EXPECT_EQ(bits.size(), 26u);
  EXPECT_EQ(NeighbourBit({-1, -1, -1}), 0);
  EXPECT_EQ(NeighbourBit({-1, 0, 0}), 12);
  EXPECT_EQ(NeighbourBit({1, 0, 0}), 13);
  EXPECT_EQ(NeighbourBit({0, 0, 1}), 21);
  EXPECT_EQ(NeighbourBit({1, 1, 1}), 25);
  EXPECT_EQ(kAllNeighbours, (1u << 26) - 1);
}

TEST(LodCover, ThinRangeHasNoWholeCoarseCell) {
  // 4x1x1: no level-1 cell (2x2x2) lies wholly inside, so all stay level 0 although the
  // focus is far away; nearest-first from -x.
  const LodPolicy policy{{-1000.0, 0.0, 0.0}, {1.0}};
  const auto cover = LodCover(Range({0, 0, 0}, {3, 0, 0}), policy, kVoxel, kChunk, kBig);
  ASSERT_TRUE(cover) << cover.error();
  const std::vector<CoverChunk> expected = {
      {{0, 0, 0}, 0}, {{1, 0, 0}, 0}, {{2, 0, 0}, 0}, {{3, 0, 0}, 0}};
  EXPECT_EQ(*cover, expected);
}

TEST(LodCover, HandMadeTwoLevels) {
  // x 0..3, y 0..1, z 0..1 (64 x 32 x 32 m), focus at the origin, level 1 from 20 m: the
  // level-1 cell at x 0..1 holds the focus and splits; the one at x 2..3 is 32 m away.
  const LodPolicy policy{{0.0, 0.0, 0.0}, {20.0}};
  const auto cover = LodCover(Range({0, 0, 0}, {3, 1, 1}), policy, kVoxel, kChunk, kBig);
  ASSERT_TRUE(cover) << cover.error();
  // The level-0 chunks at x = 1 see the level-1 chunk through the +x directions whose
  // cell lies in y, z 0..1.
  const std::vector<CoverChunk> expected = {
      {{0, 0, 0}, 0},                          // centre distance^2 192
      {{0, 0, 1}, 0},                          // 704, ties in key order
      {{0, 1, 0}, 0},                          //
      {{1, 0, 0}, Bits(1, {0, 1}, {0, 1})},    //
      {{0, 1, 1}, 0},                          // 1216
      {{1, 0, 1}, Bits(1, {0, 1}, {-1, 0})},   //
      {{1, 1, 0}, Bits(1, {-1, 0}, {0, 1})},   //
      {{1, 1, 1}, Bits(1, {-1, 0}, {-1, 0})},  // 1728
      {{1, 0, 0, 1}, 0},                       // 2816
  };
  EXPECT_EQ(*cover, expected);
  EXPECT_EQ(MaskProblem(*cover), "");
}

TEST(LodCover, NegativeKeysFloorToTheirParents) {
  // The mirror image of HandMadeTwoLevels in x, y, z < 0: the coarse chunk is
  // (-2, -1, -1) @1, and the fine chunks at x = -2 see it in the -x directions.
  const LodPolicy policy{{0.0, 0.0, 0.0}, {20.0}};
  const ChunkRange r = Range({-4, -2, -2}, {-1, -1, -1});
  const auto cover = LodCover(r, policy, kVoxel, kChunk, kBig);
  ASSERT_TRUE(cover) << cover.error();
  ASSERT_EQ(cover->size(), 9u);
  EXPECT_EQ(cover->back().key, (ChunkKey{-2, -1, -1, 1}));
  for (const CoverChunk& c : *cover) {
    if (c.key == ChunkKey{-2, -1, -1}) {
      EXPECT_EQ(c.coarser_mask, Bits(-1, {-1, 0}, {-1, 0}));
    }
    if (c.key == ChunkKey{-2, -2, -2}) {
      EXPECT_EQ(c.coarser_mask, Bits(-1, {0, 1}, {0, 1}));
    }
    if (c.key.x == -1) {
      EXPECT_EQ(c.coarser_mask, 0u) << c.key.ToString();
    }
  }
  EXPECT_EQ(TilingProblem(r, *cover), "");
  EXPECT_EQ(MaskProblem(*cover), "");
}

struct Scenario {
  const char* name;
  ChunkRange range;
  LodPolicy policy;
};

std::vector<Scenario> Scenarios() {
  return {
      // Negative coordinates, the focus outside the range, three levels.
      {"offset", Range({-20, -6, -13}, {11, 5, 18}), {{-40.0, 3.0, 25.0}, {20.0, 50.0, 100.0}}},
      // Levels packed so close that the balance must split many coarse cells.
      {"tight", Range({0, 0, 0}, {31, 31, 31}), {{250.0, 260.0, 240.0}, {1.0, 2.0, 3.0, 4.0}}},
      // Odd bounds: coarse cells at the edges do not fit and split.
      {"odd", Range({-3, -1, 0}, {4, 2, 6}), {{-500.0, 0.0, 0.0}, {10.0}}},
      // Every level; cells above level 5 never fit in a 64-wide range.
      {"all_levels",
       Range({-32, -32, -32}, {31, 31, 31}),
       {{3.0, -7.0, 11.0}, {16.0, 32.0, 64.0, 128.0, 256.0, 512.0, 1024.0, 2048.0}}},
  };
}

TEST(LodCover, ScenariosTileBalanceAndFollowThePolicy) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const auto cover = LodCover(s.range, s.policy, kVoxel, kChunk, kBig);
    ASSERT_TRUE(cover) << cover.error();
    int forced = 0;
    EXPECT_EQ(TilingProblem(s.range, *cover), "");
    EXPECT_EQ(BalanceProblem(*cover), "");
    EXPECT_EQ(LevelProblem(s.policy, *cover), "");
    EXPECT_EQ(MinimalityProblem(s.range, s.policy, *cover, &forced), "");
    EXPECT_EQ(OrderProblem(s.policy.focus, *cover), "");
    EXPECT_EQ(MaskProblem(*cover), "");
    std::set<int> levels;
    for (const CoverChunk& c : *cover) levels.insert(c.key.level);
    EXPECT_GE(levels.size(), 2u) << "the scenario should mix levels";
    if (std::string(s.name) == "tight") {
      EXPECT_GT(forced, 0) << "the balance should split";
    }
  }
}

TEST(LodCover, WithoutLevelsItIsTheRangeNearestFirst) {
  const ChunkRange r = Range({-5, -2, 3}, {4, 3, 9});
  const LodPolicy policy{{7.0, -3.0, 90.0}, {}};
  const auto cover = LodCover(r, policy, kVoxel, kChunk, kBig);
  ASSERT_TRUE(cover) << cover.error();
  std::vector<ChunkKey> keys = ChunksOfRange(r);
  SortNearestFirst(&keys, policy.focus, kVoxel, kChunk);
  ASSERT_EQ(cover->size(), keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ((*cover)[i].key, keys[i]);
    EXPECT_EQ((*cover)[i].coarser_mask, 0u);
  }
}

TEST(LodCover, EmptyRangeGivesAnEmptyCover) {
  const auto cover = LodCover(Range({1, 0, 0}, {0, 5, 5}), LodPolicy{}, kVoxel, kChunk, 0);
  ASSERT_TRUE(cover) << cover.error();
  EXPECT_TRUE(cover->empty());
}

TEST(LodCover, FailsPastTheCap) {
  const Scenario s = Scenarios()[0];
  const auto full = LodCover(s.range, s.policy, kVoxel, kChunk, kBig);
  ASSERT_TRUE(full) << full.error();
  const uint64_t n = full->size();
  EXPECT_TRUE(LodCover(s.range, s.policy, kVoxel, kChunk, n));
  const auto over = LodCover(s.range, s.policy, kVoxel, kChunk, n - 1);
  ASSERT_FALSE(over);
  EXPECT_NE(over.error().find("more than " + std::to_string(n - 1) + " chunks"), std::string::npos)
      << over.error();
  // The balance's splits count too: the tight scenario grows during balancing.
  const Scenario t = Scenarios()[1];
  const auto tight = LodCover(t.range, t.policy, kVoxel, kChunk, kBig);
  ASSERT_TRUE(tight) << tight.error();
  EXPECT_TRUE(LodCover(t.range, t.policy, kVoxel, kChunk, tight->size()));
  EXPECT_FALSE(LodCover(t.range, t.policy, kVoxel, kChunk, tight->size() - 1));
}

TEST(LodCover, HugeRangesFailWithoutBeingBuilt) {
  // 2e6^3 level-0 chunks: the top cells alone are too many, with or without levels.
  const ChunkRange huge = Range({-1000000, -1000000, -1000000}, {999999, 999999, 999999});
  EXPECT_FALSE(LodCover(huge, LodPolicy{}, kVoxel, kChunk, 4096));
  LodPolicy eight{{0.0, 0.0, 0.0}, {16.0, 32.0, 64.0, 128.0, 256.0, 512.0, 1024.0, 2048.0}};
  EXPECT_FALSE(LodCover(huge, eight, kVoxel, kChunk, 4096));
  // Few top cells (4^3 of level 8) but about a million level-0 chunks within 1 km of the
  // focus: the descent stops at the cap.
  const ChunkRange r = Range({-512, -512, -512}, {511, 511, 511});
  LodPolicy far{{0.0, 0.0, 0.0}, {1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0, 7000.0, 8000.0}};
  const auto cover = LodCover(r, far, kVoxel, kChunk, 4096);
  ASSERT_FALSE(cover);
  EXPECT_NE(cover.error().find("more than 4096 chunks"), std::string::npos) << cover.error();
}

TEST(LodCover, RejectsBadGeometry) {
  const ChunkRange r = Range({0, 0, 0}, {1, 1, 1});
  EXPECT_FALSE(LodCover(r, LodPolicy{}, 0.0, kChunk, kBig));
  EXPECT_FALSE(LodCover(r, LodPolicy{}, std::nan(""), kChunk, kBig));
  EXPECT_FALSE(LodCover(r, LodPolicy{}, kVoxel, 0, kBig));
  const int64_t past = int64_t{std::numeric_limits<int32_t>::max()} + 1;
  const auto outside = LodCover(Range({0, 0, 0}, {past, 0, 0}), LodPolicy{}, kVoxel, kChunk, kBig);
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().find("int32"), std::string::npos) << outside.error();
}

TEST(LodCover, ChecksPolicies) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    LodPolicy policy;
    const char* says;
  };
  const std::vector<Bad> bad = {
      {{{0, 0, 0}, {nan}}, "level_start[0] must be finite and > 0"},
      {{{0, 0, 0}, {10.0, inf}}, "level_start[1] must be finite and > 0"},
      {{{0, 0, 0}, {0.0}}, "level_start[0] must be finite and > 0"},
      {{{0, 0, 0}, {-5.0}}, "level_start[0] must be finite and > 0"},
      {{{0, 0, 0}, {10.0, 10.0}}, "level_start[1] = 10 must be greater than level_start[0] = 10"},
      {{{0, 0, 0}, {10.0, 20.0, 15.0}}, "level_start[2] = 15 must be greater"},
      {{{0, 0, 0}, {1, 2, 3, 4, 5, 6, 7, 8, 9}}, "gives 9 level starts"},
      {{{0, nan, 0}, {10.0}}, "focus must be finite"},
  };
  const ChunkRange r = Range({0, 0, 0}, {3, 3, 3});
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.says);
    const Status s = CheckLodPolicy(b.policy);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().find(b.says), std::string::npos) << s.error();
    const auto cover = LodCover(r, b.policy, kVoxel, kChunk, kBig);
    ASSERT_FALSE(cover);
    EXPECT_EQ(cover.error(), s.error());
  }
  EXPECT_TRUE(CheckLodPolicy(LodPolicy{}));
  EXPECT_TRUE(CheckLodPolicy(LodPolicy{{1, 2, 3}, {0.5}}));
  EXPECT_TRUE(CheckLodPolicy(LodPolicy{{0, 0, 0}, {1, 2, 3, 4, 5, 6, 7, 8}}));
}

TEST(CoverOfKeys, ReproducesLodCoverInAnyOrder) {
  for (const Scenario& s : Scenarios()) {
    SCOPED_TRACE(s.name);
    const auto cover = LodCover(s.range, s.policy, kVoxel, kChunk, kBig);
    ASSERT_TRUE(cover) << cover.error();
    std::vector<CoverChunk> reversed(cover->rbegin(), cover->rend());
    std::vector<ChunkKey> keys;
    for (const CoverChunk& c : reversed) keys.push_back(c.key);
    const auto replay = CoverOfKeys(keys);
    ASSERT_TRUE(replay) << replay.error();
    EXPECT_EQ(*replay, reversed);
  }
}

TEST(CoverOfKeys, MasksOfAHandMadeCover) {
  // A level-0 chunk left of a level-1 chunk: the +x directions whose cell lies in y, z
  // 0..1, i.e. in (0, 0, 0) @1.
  const auto cover = CoverOfKeys({{-1, 0, 0}, {0, 0, 0, 1}});
  ASSERT_TRUE(cover) << cover.error();
  ASSERT_EQ(cover->size(), 2u);
  EXPECT_EQ((*cover)[0].coarser_mask, Bits(1, {0, 1}, {0, 1}));
  EXPECT_EQ((*cover)[1].coarser_mask, 0u);
  EXPECT_EQ(MaskProblem(*cover), "");
  // Not touching: two levels apart is fine.
  EXPECT_TRUE(CoverOfKeys({{-2, 0, 0}, {0, 0, 0, 2}}));
  EXPECT_TRUE(CoverOfKeys({}));
}

TEST(CoverOfKeys, RejectsBadCovers) {
  struct Bad {
    std::vector<ChunkKey> keys;
    const char* says;
  };
  const std::vector<Bad> bad = {
      {{{0, 0, 0}, {1, 0, 0}, {0, 0, 0}}, "(0, 0, 0) appears twice"},
      {{{1, 1, 1}, {0, 0, 0, 1}}, "(1, 1, 1) and (0, 0, 0 @1) overlap"},
      {{{-1, -1, -1, 1}, {-1, -1, -1, 3}}, "(-1, -1, -1 @1) and (-1, -1, -1 @3) overlap"},
      // A face, then only a corner, in common with a chunk two levels coarser.
      {{{0, 0, 0, 2}, {-1, 0, 0}}, "(-1, 0, 0) and (0, 0, 0 @2) touch but are 2 levels apart"},
      {{{0, 0, 0, 2}, {4, 4, 4}}, "(4, 4, 4) and (0, 0, 0 @2) touch"},
      {{{-1, -1, -1, 3}, {0, 0, 0}}, "(0, 0, 0) and (-1, -1, -1 @3) touch but are 3 levels"},
      {{{0, 0, 0, -1}}, "level -1, outside 0..8"},
      {{{0, 0, 0, 9}}, "level 9, outside 0..8"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.says);
    const auto cover = CoverOfKeys(b.keys);
    ASSERT_FALSE(cover);
    EXPECT_NE(cover.error().find(b.says), std::string::npos) << cover.error();
  }
}

TEST(CoverOfKeys, NeighboursPastInt32AreStillFound) {
  // The level-0 chunk at x = INT32_MAX touches (2^30, 0, 0) @1, which covers the level-0
  // positions 2^31 and 2^31 + 1 beyond int32: the key + d arithmetic must not wrap.
  const int32_t top = std::numeric_limits<int32_t>::max();
  const auto cover = CoverOfKeys({{top, 0, 0}, {int32_t{1} << 30, 0, 0, 1}});
  ASSERT_TRUE(cover) << cover.error();
  EXPECT_EQ((*cover)[0].coarser_mask, Bits(1, {0, 1}, {0, 1}));
}

}  // namespace
}  // namespace cave
