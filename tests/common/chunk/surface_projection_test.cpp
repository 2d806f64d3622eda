#include "common/chunk/surface_projection.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/chunk_generator.h"
#include "common/chunk/chunk_weld.h"
#include "tests/common/chunk/test_worlds.h"

namespace cave {
namespace {

using testing::MustBuild;

// The two-chamber world; `projection` sets surface_projection.
WorldSpec Spec(bool projection, int level_voxel_shift = 0) {
  WorldSpec s = testing::TwoChamberSpec();
  s.voxel_size = std::ldexp(0.5, -level_voxel_shift);
  s.surface_projection = projection;
  return s;
}

struct Closeness {
  size_t vertices = 0;
  size_t straddling = 0;  // the +-0.05-voxel cube around the vertex holds both materials
  double straddling_fraction() const {
    return vertices == 0 ? 0.0 : static_cast<double>(straddling) / static_cast<double>(vertices);
  }
};

// How close the chunks' vertices lie to the field's surface, in their own level's voxels.
Closeness MeasureCloseness(const WorldField& field, const std::vector<GeneratedChunk>& chunks) {
  Closeness c;
  for (const GeneratedChunk& g : chunks) {
    const int level = g.mesh.key.level;
    const WorldField& f = field.AtLevel(level);
    const double unit = std::ldexp(static_cast<double>(kPositionScale), level);
    for (size_t i = 0; i < g.mesh.positions.size(); ++i) {
      const glm::dvec3 q = glm::dvec3(g.mesh.WorldPosition(i)) / unit;
      int stone = 0;
      for (int k = 0; k < 8; ++k) {
        const glm::dvec3 d(k & 1 ? 0.05 : -0.05, k & 2 ? 0.05 : -0.05, k & 4 ? 0.05 : -0.05);
        stone += f.IsStoneAtLattice(q + d);
      }
      ++c.vertices;
      c.straddling += stone != 0 && stone != 8;
    }
  }
  return c;
}

std::vector<GeneratedChunk> Generate(const WorldField& field, int level) {
  std::vector<GeneratedChunk> out;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) out.push_back(GenerateChunk(field, ChunkKey(x, y, z, level)));
  return out;
}

// With projection, (nearly) every vertex lies within 0.05 voxel of the field's surface:
// the bisection leaves it within 1/128 voxel of a crossing along its normal. Without it
// the smoothed staircase lies tenths of a voxel off, so the same check fails (it is the
// one that fails when the projection step is disabled). At level 0 and at level 1 (2x
// voxels, the same field).
TEST(SurfaceProjection, VerticesLieOnTheFieldsSurface) {
  for (int level : {0, 1}) {
    const World on_world = MustBuild(Spec(true)), off_world = MustBuild(Spec(false));
    const WorldField on_field(on_world), off_field(off_world);
    const Closeness on = MeasureCloseness(on_field, Generate(on_field, level));
    const Closeness off = MeasureCloseness(off_field, Generate(off_field, level));
    std::printf("level %d: straddling %.3f with projection (%zu vertices), %.3f without (%zu)\n",
                level, on.straddling_fraction(), on.vertices, off.straddling_fraction(),
                off.vertices);
    EXPECT_GT(on.vertices, 500u);
    EXPECT_GT(on.straddling_fraction(), 0.9) << "level " << level;
    EXPECT_LT(off.straddling_fraction(), 0.5) << "level " << level;
  }
}

// The point found is a material change: just inside it along n the material is that of
// the segment's start, just past it the other one (within the 1/128-voxel tolerance).
TEST(SurfaceProjection, ProjectOntoSurfaceBracketsACrossing) {
  const World world = MustBuild(Spec(true));
  const WorldField field(world);
  const GeneratedChunk c = GenerateChunk(field, ChunkKey(0, 0, 0));
  ASSERT_GT(c.mesh.positions.size(), 100u);
  WorldField::PointCache scratch;
  size_t moved = 0, bracketed = 0;
  for (size_t i = 0; i < c.mesh.positions.size(); ++i) {
    // Start half a voxel off the mesh along the encoded normal: a crossing lies within
    // the segment, and the projection must bracket it.
    const glm::dvec3 n = DecodeOctahedral(c.mesh.normals[i]);
    const glm::dvec3 q = glm::dvec3(c.mesh.WorldPosition(i)) / double(kPositionScale) + 0.2 * n;
    const glm::dvec3 p = ProjectOntoSurface(field, q, n, kSurfaceProjectionSteps, &scratch);
    if (p == q) continue;
    ++moved;
    const double tol = std::ldexp(1.0, -kSurfaceProjectionSteps - 1) * 1.0001;
    const bool a = field.IsStoneAtLattice(p - tol * n, &scratch);
    const bool b = field.IsStoneAtLattice(p + tol * n, &scratch);
    bracketed += a != b;
  }
  EXPECT_GT(moved, c.mesh.positions.size() / 2);
  EXPECT_EQ(bracketed, moved);
  // Without a crossing within half a voxel the point stays (deep in the rock here).
  const glm::dvec3 rock(-40.0, -40.0, -40.0);
  EXPECT_EQ(ProjectOntoSurface(field, rock, glm::dvec3(0, 1, 0), 6, &scratch), rock);
  EXPECT_EQ(ProjectOntoSurface(field, glm::dvec3(3.5, 3.5, 3.5), glm::dvec3(0.0), 6, &scratch),
            glm::dvec3(3.5, 3.5, 3.5));
}

// Level-0 regions and level-1 regions weld without a crack with projection on (the
// mixed-level covers are in coarse_band_test.cpp, which runs with the default, on).
TEST(SurfaceProjection, RegionsStaySeamless) {
  const World world = MustBuild(Spec(true));
  const WorldField field(world);
  for (int level : {0, 1}) {
    const std::vector<GeneratedChunk> chunks = Generate(field, level);
    std::vector<const ChunkMesh*> meshes;
    for (const GeneratedChunk& g : chunks) meshes.push_back(&g.mesh);
    const RegionReport r = ValidateRegion(meshes, world.spec().voxel_size);
    EXPECT_TRUE(r.seamless()) << "level " << level << ": " << r.interior_open_edges << " cracks";
  }
}

}  // namespace
}  // namespace cave
