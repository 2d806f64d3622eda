#include "common/chunk/coarse_band.h"

#include <algorithm>
#include <map>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/chunk_encoding.h"
#include "common/chunk/chunk_generator.h"
#include "common/chunk/chunk_weld.h"
#include "common/chunk/lod_cover.h"
#include "common/chunk/region.h"
#include "tests/common/chunk/test_worlds.h"

namespace cave {
namespace {

using testing::MustBuild;

// The two-chamber world at 0.125 m voxels in chunks of 32 (LodSupported: more than
// 4W + 1 = 21 voxels): 4 m chunks, so that the box [2, 6) x [0, 4) x [0, 4) of level-0
// chunks has surface in each of its eight octants.
WorldSpec TwoChamberSpec(uint64_t seed = 5, bool projection = true) {
  WorldSpec spec = testing::TwoChamberSpec(seed);
  spec.voxel_size = 0.125;
  spec.chunk_size = 32;
  spec.surface_projection = projection;
  return spec;
}
const glm::ivec3 kBoxLo(2, 0, 0);

// The coarser mask of every chunk of a cover, by brute force: the same-level cell in
// direction d is covered by a coarser chunk iff the cover holds that cell's parent.
std::map<ChunkKey, uint32_t> Masks(const std::vector<ChunkKey>& cover) {
  const std::set<ChunkKey> set(cover.begin(), cover.end());
  std::map<ChunkKey, uint32_t> out;
  for (const ChunkKey& k : cover) {
    uint32_t mask = 0;
    for (int bit = 0; bit < 26; ++bit) {
      const glm::ivec3 d = NeighbourDirection(bit);
      if (set.count(ChunkKey(k.x + d.x, k.y + d.y, k.z + d.z, k.level).Parent()) != 0)
        mask |= 1u << bit;
    }
    out[k] = mask;
  }
  return out;
}

// The level-0 box [lo, lo + 4)^3 (lo even): the level-0 chunks of the 2^3 block at
// `fine` (each component 0 or 1, in level-1 cells) and level-1 chunks elsewhere. The
// block's far corner is a point where eight chunks of two levels meet.
std::vector<ChunkKey> TwoLevelCover(const glm::ivec3& lo, const glm::ivec3& fine) {
  std::vector<ChunkKey> cover;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) {
        const glm::ivec3 c = lo / 2 + glm::ivec3(x, y, z);
        if (glm::ivec3(x, y, z) != fine) {
          cover.push_back(ChunkKey(c.x, c.y, c.z, 1));
          continue;
        }
        for (int k = 0; k < 8; ++k)
          cover.push_back(
              ChunkKey(2 * c.x + (k & 1), 2 * c.y + (k >> 1 & 1), 2 * c.z + (k >> 2), 0));
      }
  return cover;
}

std::map<ChunkKey, GeneratedChunk> Generate(const WorldField& field,
                                            const std::map<ChunkKey, uint32_t>& masks) {
  std::map<ChunkKey, GeneratedChunk> out;
  for (const auto& [key, mask] : masks) out[key] = GenerateChunk(field, key, mask);
  return out;
}

RegionReport Validate(const std::map<ChunkKey, GeneratedChunk>& chunks, double voxel_size) {
  std::vector<const ChunkMesh*> meshes;
  for (const auto& [key, c] : chunks) meshes.push_back(&c.mesh);
  return ValidateRegion(meshes, voxel_size);
}

size_t Triangles(const std::map<ChunkKey, GeneratedChunk>& chunks, int level) {
  size_t n = 0;
  for (const auto& [key, c] : chunks) n += key.level == level ? c.mesh.triangles.size() : 0;
  return n;
}

TEST(CoarseBandTest, LodSupportedNeedsRoomForTheBand) {
  WorldSpec spec = TwoChamberSpec();
  EXPECT_TRUE(LodSupported(spec).has_value());  // 32 > 4 * 5 + 1
  spec.chunk_size = 16;
  const Status s = LodSupported(spec);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().find("chunk_size"), std::string::npos);
}

TEST(CoarseBandTest, LevelOneRegionIsSeamless) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  std::map<ChunkKey, uint32_t> cover;
  for (int k = 0; k < 8; ++k) cover[ChunkKey(k & 1, k >> 1 & 1, k >> 2, 1)] = 0;
  const auto chunks = Generate(field, cover);
  EXPECT_GT(Triangles(chunks, 1), 1000u);
  const RegionReport r = Validate(chunks, world.spec().voxel_size);
  EXPECT_EQ(r.normal_mismatches, 0u);
  EXPECT_TRUE(r.seamless()) << r.interior_open_edges << " cracks";
}

// Every corner placement of the fine block, two seeds, with and without surface
// projection: the mixed cover welds into a closed manifold except on its outer boundary.
// Without the coarse band (every mask cleared) the same cover cracks along the level
// border wherever the surface crosses it, so the check can fail.
TEST(CoarseBandTest, TwoLevelCoversAreSeamless) {
  for (const auto& [seed, projection] :
       {std::pair{5u, true}, std::pair{9u, true}, std::pair{5u, false}, std::pair{9u, false}}) {
    const World world = MustBuild(TwoChamberSpec(seed, projection));
    const WorldField field(world);
    int crossed = 0;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::ivec3 fine(corner & 1, corner >> 1 & 1, corner >> 2);
      const auto masks = Masks(TwoLevelCover(kBoxLo, fine));
      const auto chunks = Generate(field, masks);
      SCOPED_TRACE(::testing::Message()
                   << "seed " << seed << " projection " << projection << " corner " << corner);
      EXPECT_GT(Triangles(chunks, 1), 0u);
      const RegionReport r = Validate(chunks, world.spec().voxel_size);
      EXPECT_EQ(r.normal_mismatches, 0u);
      EXPECT_TRUE(r.seamless()) << r.interior_open_edges << " cracks, "
                                << r.interior_nonmanifold_vertices << " pinched, "
                                << r.mesh.nonmanifold_edges << " non-manifold edges";
      if (Triangles(chunks, 0) == 0) continue;  // the surface misses this octant
      std::map<ChunkKey, uint32_t> unbanded = masks;
      for (auto& [key, mask] : unbanded) mask = 0;
      const RegionReport broken = Validate(Generate(field, unbanded), world.spec().voxel_size);
      EXPECT_GT(broken.interior_open_edges, 0u);
      ++crossed;
    }
    EXPECT_GE(crossed, 6);
  }
}

// Three levels: a level-0 block in a level-1 shell in a level-2 shell.
TEST(CoarseBandTest, ThreeLevelCoverIsSeamless) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  std::vector<ChunkKey> cover = TwoLevelCover(glm::ivec3(0), glm::ivec3(0));
  for (int k = 1; k < 8; ++k) cover.push_back(ChunkKey(k & 1, k >> 1 & 1, k >> 2, 2));
  const auto chunks = Generate(field, Masks(cover));
  EXPECT_GT(Triangles(chunks, 2), 0u);
  const RegionReport r = Validate(chunks, world.spec().voxel_size);
  EXPECT_EQ(r.normal_mismatches, 0u);
  EXPECT_TRUE(r.seamless()) << r.interior_open_edges << " cracks";
}

// A chunk's bytes are a function of (key, level, mask): the same in any order and on
// any thread, whatever the previous chunk of the thread's pipeline was.
TEST(CoarseBandTest, BytesDoNotDependOnOrderOrThread) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  const auto masks = Masks(TwoLevelCover(kBoxLo, glm::ivec3(1, 0, 1)));
  const auto forward = Generate(field, masks);
  std::vector<std::pair<ChunkKey, uint32_t>> reversed(masks.rbegin(), masks.rend());
  std::map<ChunkKey, uint64_t> other;
  std::thread t([&] {
    for (const auto& [key, mask] : reversed) other[key] = GenerateChunk(field, key, mask).hash;
  });
  t.join();
  for (const auto& [key, c] : forward) EXPECT_EQ(other[key], c.hash) << key.ToString();
  // A fresh field (another process's cache state) gives the same bytes too.
  const WorldField fresh(world);
  for (const auto& [key, c] : forward)
    EXPECT_EQ(GenerateChunk(fresh, key, masks.at(key)).bytes, c.bytes) << key.ToString();
}

// A viewer walking through the world: after each move it asks for the new cover, keeps
// the chunks it holds whose (key, level, mask) is still in it, fetches the rest, and the
// set it then holds (old and new chunks together) must weld without a crack.
TEST(CoarseBandTest, CoversAfterASequenceOfMovesAreSeamless) {
  for (uint64_t seed : {5u, 9u}) {
    const World world = MustBuild(TwoChamberSpec(seed));
    const WorldField field(world);
    const double vs = world.spec().voxel_size;
    const int s = world.spec().chunk_size;
    const ChunkRange range = ChunkRangeOfBox(glm::dvec3(0.0), glm::dvec3(63.9), vs, s);
    std::map<std::pair<ChunkKey, uint32_t>, GeneratedChunk> held;
    size_t kept = 0, fetched = 0;
    for (int step = 0; step < 5; ++step) {
      const LodPolicy policy{glm::dvec3(4.0 + 6.0 * step, 5.0, 8.0), {4.0, 8.0}};
      Expected<std::vector<CoverChunk>> cover = LodCover(range, policy, vs, s, 4096);
      ASSERT_TRUE(cover.has_value()) << cover.error();
      std::map<std::pair<ChunkKey, uint32_t>, GeneratedChunk> next;
      for (const CoverChunk& c : *cover) {
        const auto id = std::make_pair(c.key, c.coarser_mask);
        auto it = held.find(id);
        if (it != held.end()) {
          next[id] = std::move(it->second);
          ++kept;
        } else {
          next[id] = GenerateChunk(field, c.key, c.coarser_mask);
          ++fetched;
        }
      }
      held = std::move(next);
      std::vector<const ChunkMesh*> meshes;
      std::set<int> levels;
      for (const auto& [id, c] : held) {
        meshes.push_back(&c.mesh);
        levels.insert(id.first.level);
      }
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " step " << step);
      EXPECT_EQ(levels.size(), 3u);
      const RegionReport r = ValidateRegion(meshes, vs);
      EXPECT_EQ(r.normal_mismatches, 0u);
      EXPECT_TRUE(r.seamless()) << r.interior_open_edges << " cracks";
    }
    EXPECT_GT(kept, 0u);              // moves reuse most chunks...
    EXPECT_GT(fetched, held.size());  // ...and change some
  }
}

TEST(CoarseBandTest, EncodingCarriesTheLevel) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  const GeneratedChunk c = GenerateChunk(field, ChunkKey(0, 0, 0, 1));
  ASSERT_GT(c.mesh.triangles.size(), 0u);
  uint32_t version = 0;
  const Expected<ChunkMesh> back = DecodeChunk(c.bytes, &version);
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(back->key, ChunkKey(0, 0, 0, 1));
  EXPECT_EQ(back->WorldPosition(0), c.mesh.WorldPosition(0));
  // A level beyond kMaxLevel is refused.
  std::string bad = c.bytes;
  bad[23] = static_cast<char>(kMaxLevel + 1);
  EXPECT_FALSE(DecodeChunk(bad, &version).has_value());
}

}  // namespace
}  // namespace cave
