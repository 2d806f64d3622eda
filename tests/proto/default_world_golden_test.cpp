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

#include "common/chunk/chunk_encoding.h"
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

// The golden file of generator 3, the last without surface projection: the pure
// Laplacian pipeline of thesis chapter 4.
constexpr char kGenerator3Chunks[] =
    "0 5 -13 eb2fcf8526dd20d1 968\n"
    "1 5 -13 437d48cc4a2a35b1 1156\n"
    "2 5 -13 b8efa6dad8ca3fa6 0\n"
    "0 6 -13 e6ef9832e5ea657f 4492\n"
    "1 6 -13 4c392171f09dc303 2396\n"
    "2 6 -13 bae43857e097ac51 0\n"
    "0 5 -12 7ce617cb21a58eb2 908\n"
    "1 5 -12 eea72dd473e9971a 1644\n"
    "2 5 -12 c01b6e2d9e5191fc 0\n"
    "0 6 -12 2fc09a73c8c2a796 3404\n"
    "1 6 -12 733c5c37be695ea7 5108\n"
    "2 6 -12 a9e0f87f1f8c16de 0\n"
    "0 5 -11 a69ada078ce26789 3284\n"
    "1 5 -11 d825f98a8cccc891 466\n"
    "2 5 -11 018dc540653c1669 0\n"
    "0 6 -11 5f58be6c922b79fc 1474\n"
    "1 6 -11 fdac3d72ad64c17a 364\n"
    "2 6 -11 00f76041a1f8d958 0\n";

// With surface_projection off the chunks are generator 3's: the same meshes, so the same
// bytes once encoded under version 3 (the version is the only other difference).
TEST(DefaultWorldGolden, WithoutProjectionChunksAreGenerator3s) {
  auto spec = LoadWorldSpec("default");
  ASSERT_TRUE(spec) << spec.error();
  spec->surface_projection = false;
  const auto world = World::Build(*spec);
  ASSERT_TRUE(world) << world.error();
  const WorldField field(*world);
  std::ostringstream actual;
  for (const ChunkKey& k : GoldenKeys(*world)) {
    const GeneratedChunk c = GenerateChunk(field, k);
    char line[96];
    std::snprintf(line, sizeof line, "%d %d %d %016llx %zu\n", k.x, k.y, k.z,
                  static_cast<unsigned long long>(ChunkHash(c.mesh, 3)), c.mesh.triangles.size());
    actual << line;
  }
  EXPECT_EQ(actual.str(), kGenerator3Chunks);
}

}  // namespace
}  // namespace cave
