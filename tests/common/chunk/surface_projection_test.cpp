#include "common/chunk/surface_projection.h"

#include <cmath>
#include <cstdio>
#include <cstring>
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

// A bisection of one segment, written out point by point with the one-point rule
// (WorldField::IsStoneAtLattice(lattice)): what the batch must reproduce bit for bit.
glm::dvec3 OnePointBisection(const WorldField& field, const glm::dvec3& q, const glm::dvec3& n,
                             int steps) {
  double lo = -0.5, hi = 0.5;
  const bool lo_stone = field.IsStoneAtLattice(q + lo * n);
  if (field.IsStoneAtLattice(q + hi * n) == lo_stone) return q;
  for (int i = 0; i < steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    (field.IsStoneAtLattice(q + mid * n) == lo_stone ? lo : hi) = mid;
  }
  return q + (0.5 * (lo + hi)) * n;
}

// Segments half a voxel off a generated chunk's vertices along their encoded normals (a
// crossing lies within each), plus ones deep in the rock, with a zero normal, and
// non-finite.
void Segments(const WorldField& field, std::vector<glm::dvec3>* q, std::vector<glm::dvec3>* n) {
  const GeneratedChunk c = GenerateChunk(field, ChunkKey(0, 0, 0));
  ASSERT_GT(c.mesh.positions.size(), 100u);
  for (size_t i = 0; i < c.mesh.positions.size(); ++i) {
    const glm::dvec3 d = DecodeOctahedral(c.mesh.normals[i]);
    q->push_back(glm::dvec3(c.mesh.WorldPosition(i)) / double(kPositionScale) + 0.2 * d);
    n->push_back(d);
  }
  q->push_back(glm::dvec3(-40.0, -40.0, -40.0));
  n->push_back(glm::dvec3(0, 1, 0));
  q->push_back(glm::dvec3(3.5, 3.5, 3.5));
  n->push_back(glm::dvec3(0.0));
  q->push_back(glm::dvec3(std::nan(""), 3.5, 3.5));
  n->push_back(glm::dvec3(0, 1, 0));
}

// The point found is a material change: just inside it along n the material is that of
// the segment's start, just past it the other one (within the 1/128-voxel tolerance).
TEST(SurfaceProjection, ProjectOntoSurfaceBracketsACrossing) {
  const World world = MustBuild(Spec(true));
  const WorldField field(world);
  std::vector<glm::dvec3> q, n;
  Segments(field, &q, &n);
  std::vector<glm::dvec3> p(q.size());
  ProjectionScratch scratch;
  ProjectOntoSurface(field, q.data(), n.data(), q.size(), kSurfaceProjectionSteps, p.data(),
                     &scratch);
  size_t moved = 0, bracketed = 0;
  for (size_t i = 0; i + 3 < q.size(); ++i) {
    if (p[i] == q[i]) continue;
    ++moved;
    const double tol = std::ldexp(1.0, -kSurfaceProjectionSteps - 1) * 1.0001;
    bracketed +=
        field.IsStoneAtLattice(p[i] - tol * n[i]) != field.IsStoneAtLattice(p[i] + tol * n[i]);
  }
  EXPECT_GT(moved, q.size() / 2);
  EXPECT_EQ(bracketed, moved);
  // Without a crossing within half a voxel the point stays (deep in the rock, no normal,
  // a non-finite point: the outside, stone at both ends).
  for (size_t i = q.size() - 3; i < q.size(); ++i) {
    EXPECT_EQ(std::memcmp(&p[i], &q[i], sizeof(glm::dvec3)), 0) << i;
  }
}

// The batch is the one-point bisection bit for bit, whatever else is in the batch: all
// segments at once, in reverse order, one at a time, and with the scratch handed from
// field to field (level 0, level 1, level 0 again).
TEST(SurfaceProjection, BatchIsTheOnePointBisectionBitForBit) {
  const World world = MustBuild(Spec(true));
  const WorldField field(world);
  std::vector<glm::dvec3> q, n;
  Segments(field, &q, &n);
  ProjectionScratch scratch;
  for (int level : {0, 1, 0}) {
    const WorldField& f = field.AtLevel(level);
    const double to_lattice = std::ldexp(1.0, -level);
    std::vector<glm::dvec3> lq(q.size()), expected(q.size());
    for (size_t i = 0; i < q.size(); ++i) {
      lq[i] = to_lattice * q[i];
      expected[i] = OnePointBisection(f, lq[i], n[i], kSurfaceProjectionSteps);
    }
    std::vector<glm::dvec3> all(q.size()), reversed(q.size()), single(q.size());
    ProjectOntoSurface(f, lq.data(), n.data(), q.size(), kSurfaceProjectionSteps, all.data(),
                       &scratch);
    std::vector<glm::dvec3> rq(lq.rbegin(), lq.rend()), rn(n.rbegin(), n.rend());
    ProjectOntoSurface(f, rq.data(), rn.data(), q.size(), kSurfaceProjectionSteps, reversed.data(),
                       &scratch);
    for (size_t i = 0; i < q.size(); ++i)
      ProjectOntoSurface(f, &lq[i], &n[i], 1, kSurfaceProjectionSteps, &single[i], &scratch);
    size_t differences = 0, moved = 0;
    for (size_t i = 0; i < q.size(); ++i) {
      const size_t r = q.size() - 1 - i;
      differences += std::memcmp(&all[i], &expected[i], sizeof(glm::dvec3)) != 0;
      differences += std::memcmp(&reversed[r], &expected[i], sizeof(glm::dvec3)) != 0;
      differences += std::memcmp(&single[i], &expected[i], sizeof(glm::dvec3)) != 0;
      moved += !(expected[i] == lq[i]);
    }
    EXPECT_EQ(differences, 0u) << "level " << level;
    EXPECT_GT(moved, q.size() / 4) << "level " << level;
  }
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
