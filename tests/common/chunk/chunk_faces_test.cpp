// ChunkOwnFaces against the path it replaces: the chunk's octree (insert, trim, band
// refinement) and the air flood fill from every air leaf (chunk_faces.h says why they
// agree); AddMarginFaces against the voxel-by-voxel rule.
#include "common/chunk/chunk_faces.h"

#include <bit>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/chunk_pipeline.h"
#include "common/noise/prng.h"
#include "common/octree/flood_fill.h"
#include "common/octree/octree.h"
#include "common/surface/occupancy.h"
#include "tests/common/chunk/test_worlds.h"

namespace cave {
namespace {

std::vector<BoundaryFace> OctreeFaces(const VoxelGrid& window, const glm::ivec3& origin,
                                      const glm::ivec3& chunk_lo, int size, int band) {
  const Occupancy occ{&window, origin};
  Octree tree(std::countr_zero(static_cast<unsigned>(size)) + 1);
  for (int z = 0; z < size; ++z)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        if (occ.Stone(chunk_lo + glm::ivec3(x, y, z))) tree.InsertStone(x, y, z);
  tree.Trim();
  tree.Refine([&](const OctreeNode& n, int s) {
    const int lo[3] = {n.x, n.y, n.z};
    for (int a = 0; a < 3; ++a)
      if (lo[a] < band || lo[a] + s > size - band) return true;
    return false;
  });
  std::vector<uint32_t> seeds;
  for (uint32_t id : tree.Leaves())
    if (tree.node(id).material == Material::kAir) seeds.push_back(id);
  FloodFillAir(&tree, seeds, [&](const glm::ivec3& v) { return occ.Stone(chunk_lo + v); });
  return CollectBoundaryFaces(tree, chunk_lo);
}

std::vector<BoundaryFace> VoxelMarginFaces(const VoxelGrid& window, const glm::ivec3& origin,
                                           const glm::ivec3& chunk_lo, int size, int margin) {
  const Occupancy occ{&window, origin};
  std::vector<BoundaryFace> faces;
  const glm::ivec3 lo = chunk_lo - margin, hi = chunk_lo + size + margin;
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) {
        const glm::ivec3 v(x, y, z), c = v - chunk_lo;
        const bool inside =
            c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < size && c.y < size && c.z < size;
        if (inside || occ.Stone(v)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = -1; side <= 1; side += 2) {
            glm::ivec3 w = v;
            w[axis] += side;
            if (!occ.Stone(w)) continue;
            BoundaryFace f;
            f.axis = static_cast<uint8_t>(axis);
            f.plane = side > 0 ? v[axis] + 1 : v[axis];
            f.u0 = v[(axis + 1) % 3];
            f.v0 = v[(axis + 2) % 3];
            f.normal_positive = side < 0;
            faces.push_back(f);
          }
      }
  return faces;
}

// A window with stone blobs of random sizes, so that the interior has homogeneous
// cubes of every level as well as mixed ones.
VoxelGrid BlobWindow(Prng* rng, int n, int blobs) {
  VoxelGrid g(n, n, n, rng->Below(2) == 0);
  for (int i = 0; i < blobs; ++i) {
    const int s = 1 + static_cast<int>(rng->Below(12));
    g.FillCube(static_cast<int>(rng->Below(n)), static_cast<int>(rng->Below(n)),
               static_cast<int>(rng->Below(n)), s, rng->Below(2) == 0);
  }
  return g;
}

TEST(ChunkFaces, MatchTheOctreeAndFloodFillOnRandomWindows) {
  Prng rng(17);
  ChunkFaceScratch scratch;
  std::vector<BoundaryFace> faces;
  size_t big_faces = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int size = 8 << (trial % 3), band = 2 + trial % 3, margin = band;
    const int n = size + 2 * (margin + 1);
    const VoxelGrid window = BlobWindow(&rng, n, 5 + trial % 40);
    const glm::ivec3 origin(static_cast<int>(rng.Below(100)) - 50, -7, 3 * trial);
    const glm::ivec3 chunk_lo = origin + margin + 1;
    ChunkOwnFaces(window, origin, chunk_lo, size, band, &scratch, &faces);
    const std::vector<BoundaryFace> want = OctreeFaces(window, origin, chunk_lo, size, band);
    ASSERT_EQ(faces, want) << "trial " << trial;
    for (const BoundaryFace& f : faces) big_faces += f.size > 1;
    std::vector<BoundaryFace> margin_faces, want_margin;
    AddMarginFaces(window, origin, chunk_lo, size, margin, &margin_faces);
    want_margin = VoxelMarginFaces(window, origin, chunk_lo, size, margin);
    ASSERT_EQ(margin_faces, want_margin) << "trial " << trial;
  }
  EXPECT_GT(big_faces, 0u);  // the merged-leaf cases were exercised
}

TEST(ChunkFaces, MatchTheOctreeAndFloodFillOnWorldChunks) {
  const World world = testing::MustBuild(testing::TwoChamberSpec());
  const WorldField field(world);
  ChunkPipeline pipeline(field);
  ChunkFaceScratch scratch;
  std::vector<BoundaryFace> faces;
  const int size = world.spec().chunk_size, band = world.spec().smooth_iterations + 2;
  size_t total = 0;
  for (int z = -1; z <= 2; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 3; ++x) {
        const ChunkKey key{x, y, z};
        pipeline.Classify(key);
        pipeline.Cleanup();
        const glm::ivec3 lo = key.Origin(size);
        ChunkOwnFaces(pipeline.window(), pipeline.window_origin(), lo, size, band, &scratch,
                      &faces);
        ASSERT_EQ(faces, OctreeFaces(pipeline.window(), pipeline.window_origin(), lo, size, band))
            << x << " " << y << " " << z;
        total += faces.size();
      }
  EXPECT_GT(total, 1000u);
}

}  // namespace
}  // namespace cave
