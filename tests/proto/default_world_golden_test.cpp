// Golden hashes of fixed chunks of the embedded default world. A change in any chunk's bytes must
// be deliberate: bump kGeneratorVersion (common/world/world_spec.h) and regenerate, as
// tests/golden/README.md says.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/chunk_generator.h"
#include "common/chunk/lod_cover.h"
#include "common/chunk/region.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

const char* GoldenPath() {
  return CAVE_GOLDEN_DIR "/default_world_chunks.txt";
}

// The 3 x 2 x 3 chunks around the one holding the spawn point: the spawn chamber, its
// walls, and chunk corners where eight chunks meet.
std::vector<ChunkKey> GoldenKeys(const World& world) {
  const int s = world.spec().chunk_size;
  const glm::dvec3 spawn_voxel = world.spawn() / world.spec().voxel_size;
  const ChunkKey c = ChunkOfVoxel(glm::ivec3(glm::floor(spawn_voxel)), s);
  std::vector<ChunkKey> keys;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 0; ++dy)
      for (int dx = -1; dx <= 1; ++dx) keys.push_back({c.x + dx, c.y + dy, c.z + dz});
  return keys;
}

// Chunks of a level-of-detail cover around the spawn (lod_cover.h), nearest first: level-0
// chunks next to coarser ones (nonzero coarser mask), and level-1 and level-2 chunks.
std::vector<CoverChunk> GoldenCoverChunks(const World& world) {
  const int s = world.spec().chunk_size;
  const double metres = world.spec().voxel_size * s;
  const glm::dvec3 lo = world.spawn() - 8.0 * metres, hi = world.spawn() + 8.0 * metres;
  const ChunkRange range = ChunkRangeOfBox(lo, hi, world.spec().voxel_size, s);
  const LodPolicy policy{world.spawn(), {1.0 * metres, 2.5 * metres}};
  Expected<std::vector<CoverChunk>> cover =
      LodCover(range, policy, world.spec().voxel_size, s, 4096);
  std::vector<CoverChunk> out;
  if (!cover) {
    ADD_FAILURE() << cover.error();
    return out;
  }
  // The nearest four of each kind: level-0 and level-1 chunks with a coarser neighbour,
  // level-1 chunks without, level-2 chunks.
  int taken[4] = {0, 0, 0, 0};
  for (const CoverChunk& c : *cover) {
    if (c.key.level > 2 || (c.key.level == 0 && c.coarser_mask == 0)) continue;
    const int kind = c.key.level == 0 ? 0 : (c.key.level == 2 ? 3 : (c.coarser_mask != 0 ? 1 : 2));
    if (taken[kind]++ < 4) out.push_back(c);
  }
  return out;
}

TEST(DefaultWorldGolden, ChunkHashesMatchTheGoldenFile) {
  const auto spec = LoadWorldSpec("default");
  ASSERT_TRUE(spec) << spec.error();
  const auto world = World::Build(*spec);
  ASSERT_TRUE(world) << world.error();
  const WorldField field(*world);
  std::ostringstream actual;
  actual << "# generator_version " << kGeneratorVersion << "\n";
  size_t with_surface = 0;
  for (const ChunkKey& k : GoldenKeys(*world)) {
    const GeneratedChunk c = GenerateChunk(field, k);
    with_surface += !c.mesh.empty();
    char line[96];
    std::snprintf(line, sizeof line, "%d %d %d %016llx %zu\n", k.x, k.y, k.z,
                  static_cast<unsigned long long>(c.hash), c.mesh.triangles.size());
    actual << line;
  }
  EXPECT_GE(with_surface, 6u) << "the golden chunks should hold cave surface";
  // Coarse chunks and chunks next to coarser ones: "x y z hash triangles level mask".
  size_t levels_seen = 0, masked = 0;
  for (const CoverChunk& cc : GoldenCoverChunks(*world)) {
    const GeneratedChunk c = GenerateChunk(field, cc.key, cc.coarser_mask);
    levels_seen |= size_t{1} << cc.key.level;
    masked += cc.coarser_mask != 0;
    char line[128];
    std::snprintf(line, sizeof line, "%d %d %d %016llx %zu %d %07x\n", cc.key.x, cc.key.y, cc.key.z,
                  static_cast<unsigned long long>(c.hash), c.mesh.triangles.size(), cc.key.level,
                  cc.coarser_mask);
    actual << line;
  }
  EXPECT_EQ(levels_seen, 7u) << "levels 0, 1 and 2 should be among the golden cover chunks";
  EXPECT_GE(masked, 8u);
  if (std::getenv("CAVE_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(GoldenPath()) << actual.str();
    GTEST_SKIP() << "wrote " << GoldenPath();
  }
  std::ifstream in(GoldenPath());
  ASSERT_TRUE(in) << "missing " << GoldenPath() << "; see tests/golden/README.md";
  std::stringstream expected;
  expected << in.rdbuf();
  EXPECT_EQ(actual.str(), expected.str())
      << "chunk bytes changed: if deliberate, bump kGeneratorVersion and regenerate "
         "(tests/golden/README.md)";
}

}  // namespace
}  // namespace cave
