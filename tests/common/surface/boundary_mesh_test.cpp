#include "common/surface/boundary_mesh.h"

#include <gtest/gtest.h>

#include "common/mesh/mesh_validation.h"
#include "common/noise/prng.h"
#include "tests/common/surface/surface_test_util.h"

namespace cave {
namespace {

using testing::SurfaceOf;

// Unit air/stone faces of a classification, the outside counting as stone.
uint64_t CountUnitBoundaryFaces(const VoxelGrid& g) {
  uint64_t n = 0;
  for (int z = -1; z < g.nz(); ++z)
    for (int y = -1; y < g.ny(); ++y)
      for (int x = -1; x < g.nx(); ++x) {
        const bool s = g.GetOrStone(x, y, z);
        n += s != g.GetOrStone(x + 1, y, z);
        n += s != g.GetOrStone(x, y + 1, z);
        n += s != g.GetOrStone(x, y, z + 1);
      }
  return n;
}

// Whether every unit square of every face separates stone (behind) from air (in front).
bool FacesLieOnTheBoundary(const std::vector<BoundaryFace>& faces, const VoxelGrid& g) {
  for (const BoundaryFace& f : faces) {
    for (int i = 0; i < f.size; ++i)
      for (int j = 0; j < f.size; ++j) {
        glm::ivec3 front(0), back(0);
        front[f.axis] = f.normal_positive ? f.plane : f.plane - 1;
        back[f.axis] = f.normal_positive ? f.plane - 1 : f.plane;
        front[(f.axis + 1) % 3] = back[(f.axis + 1) % 3] = f.u0 + i;
        front[(f.axis + 2) % 3] = back[(f.axis + 2) % 3] = f.v0 + j;
        if (g.GetOrStone(front.x, front.y, front.z) || !g.GetOrStone(back.x, back.y, back.z))
          return false;
      }
  }
  return true;
}

VoxelGrid RandomCave(Prng& rng, int n, int stone_percent) {
  VoxelGrid raw(n, n, n, false);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) raw.Set(x, y, z, rng.Below(100) < uint64_t(stone_percent));
  raw.FillCube(n / 2 - 1, n / 2 - 1, n / 2 - 1, 2, false);
  return raw;
}

// Room A [1,3)^3 and the air cell (3,3,2), which touches A's (2,2,2) along the z edge
// x = y = 3, joined by a 6-connected corridor from A round to (3,3,2) (so that it is no air
// pocket): air cells meeting along an edge inside the rock.
VoxelGrid EdgeContactWithCorridor() {
  VoxelGrid raw(8, 8, 8, true);
  raw.FillCube(1, 1, 1, 2, false);
  raw.Set(3, 3, 2, false);
  for (const glm::ivec3 v : {glm::ivec3{3, 1, 1}, {4, 1, 1}, {4, 2, 1}, {4, 3, 1}, {3, 3, 1}})
    raw.Set(v.x, v.y, v.z, false);
  return raw;
}

TEST(BoundaryMesh, FaceAreaEqualsUnitBoundaryFacesAndLiesOnTheBoundary) {
  Prng rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const auto r = SurfaceOf(RandomCave(rng, 16, 20 + trial), {8, 8, 8});
    ASSERT_TRUE(r.seeded);
    EXPECT_EQ(TotalArea(r.faces), CountUnitBoundaryFaces(r.final_grid)) << "trial " << trial;
    EXPECT_TRUE(FacesLieOnTheBoundary(r.faces, r.final_grid)) << "trial " << trial;
  }
}

TEST(BoundaryMesh, BoundaryCheckFailsOnAMisplacedFace) {
  Prng rng(3);
  const auto r = SurfaceOf(RandomCave(rng, 16, 30), {8, 8, 8});
  ASSERT_FALSE(r.faces.empty());
  std::vector<BoundaryFace> moved = r.faces;
  moved[0].normal_positive = !moved[0].normal_positive;  // now facing into the stone
  EXPECT_FALSE(FacesLieOnTheBoundary(moved, r.final_grid));
}

TEST(BoundaryMesh, RandomCavesGiveClosedConformingManifolds) {
  // Random voxel soups are the hard case: edge and corner contacts everywhere, nodes of
  // every size side by side.
  Prng rng(99);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = trial % 2 == 0 ? 8 : 16;
    const auto r = SurfaceOf(RandomCave(rng, n, 25 + trial % 40), {n / 2, n / 2, n / 2});
    ASSERT_TRUE(r.seeded);
    const Mesh mesh = r.mesh.ToMesh();
    const MeshReport report = ValidateMesh(mesh);
    EXPECT_TRUE(report.closed_manifold())
        << "trial " << trial << ": open " << report.open_edges << ", non-manifold edges "
        << report.nonmanifold_edges << ", vertices " << report.nonmanifold_vertices
        << ", inconsistent " << report.inconsistent_edges << ", degenerate "
        << report.degenerate_triangles << ", duplicate " << report.duplicate_triangles;
    EXPECT_EQ(report.impossible_euler_components, 0u);
    EXPECT_EQ(CountTJunctions(mesh).value_or(999), 0u) << "trial " << trial;
    // Fronts face the air: the enclosed air volume is exactly the air voxel count
    // (negative, since the normals point into the enclosed region).
    const uint64_t air = r.final_grid.size() - r.final_grid.CountStone();
    EXPECT_DOUBLE_EQ(-SignedVolume(mesh), static_cast<double>(air)) << "trial " << trial;
  }
}

TEST(BoundaryMesh, ScratchReusedFromMeshToMeshGivesTheFreshMesh) {
  // One scratch and one output serve meshes of different sizes in turn (as a chunk
  // pipeline's do from chunk to chunk): every result equals a fresh call's, so nothing
  // of an earlier mesh leaks into a later one.
  Prng rng(7);
  BoundaryMeshScratch scratch;
  LatticeMesh reused;
  std::vector<uint32_t> reused_face;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = trial % 3 == 0 ? 16 : 8;
    const auto r = SurfaceOf(RandomCave(rng, n, 30 + 3 * trial), {n / 2, n / 2, n / 2});
    const Occupancy occ{&r.final_grid, glm::ivec3(0)};
    for (bool patch : {true, false}) {
      BoundaryMeshStats fresh_stats, reused_stats;
      std::vector<uint32_t> fresh_face;
      const LatticeMesh fresh = BuildBoundaryMesh(r.faces, occ, patch, &fresh_stats, &fresh_face);
      BuildBoundaryMesh(r.faces, occ, patch, &reused_stats, &reused_face, &scratch, &reused);
      EXPECT_EQ(reused.vertices, fresh.vertices) << "trial " << trial;
      EXPECT_EQ(reused.triangles, fresh.triangles) << "trial " << trial;
      EXPECT_EQ(reused_face, fresh_face) << "trial " << trial;
      EXPECT_EQ(reused_stats.tjunctions_split, fresh_stats.tjunctions_split);
      EXPECT_EQ(reused_stats.alternating_edge_splits, fresh_stats.alternating_edge_splits);
    }
  }
}

TEST(BoundaryMesh, AlternatingEdgesAreSplitPerAirSide) {
  // Air cells inside the rock meeting along unit edges only: room A's (2, 2, 2) and
  // (3, 3, 2) along the z edge x = y = 3 from z = 2, and A's (2, 2, 1) and the corridor's
  // (3, 3, 1) along the one below. Each such edge's ring alternates, so each of its two
  // air sides gets its own midpoint vertex (copy 16 + c, c naming the air voxel) there
  // and nowhere else, and the mesh stays a closed manifold. A ring read from the wrong
  // voxels misses them or finds others.
  const auto r = SurfaceOf(EdgeContactWithCorridor(), {1, 1, 1});
  ASSERT_TRUE(r.seeded);
  EXPECT_EQ(r.stats.alternating_edge_splits, 8u);  // each edge once per face on it (4)
  std::vector<uint8_t> copies;
  for (const SurfaceVertex& v : r.mesh.vertices) {
    if (v.copy < kMidpointCopyBase) continue;
    copies.push_back(v.copy);
    EXPECT_TRUE(v.key2 == glm::ivec3(6, 6, 3) || v.key2 == glm::ivec3(6, 6, 5));
  }
  // Per edge, the air voxels (2, 2, z) and (3, 3, z): c = 0 and c = 3.
  EXPECT_EQ(copies, (std::vector<uint8_t>{kMidpointCopyBase, kMidpointCopyBase + 3,
                                          kMidpointCopyBase, kMidpointCopyBase + 3}));
  EXPECT_TRUE(ValidateMesh(r.mesh.ToMesh()).closed_manifold());
}

TEST(BoundaryMesh, WithoutPatchingTJunctionsRemain) {
  Prng rng(1);
  const auto patched = SurfaceOf(RandomCave(rng, 16, 30), {8, 8, 8}, true);
  Prng rng2(1);
  const auto unpatched = SurfaceOf(RandomCave(rng2, 16, 30), {8, 8, 8}, false);
  EXPECT_GT(patched.stats.tjunctions_split, 0u);
  EXPECT_GT(CountTJunctions(unpatched.mesh.ToMesh()).value_or(0), 0u);
  EXPECT_GT(ValidateMesh(unpatched.mesh.ToMesh()).open_edges, 0u);
  EXPECT_EQ(patched.mesh.triangles.size(), patched.stats.triangles_before_patch +
                                               patched.stats.tjunctions_split +
                                               patched.stats.alternating_edge_splits);
}

// Hand-made contacts the thesis does not treat: two stone cubes touching along an edge
// or at a corner, and two air cells touching along an edge.
TEST(BoundaryMesh, EdgeAndCornerContactsAreSplitIntoManifolds) {
  struct Case {
    const char* name;
    std::vector<glm::ivec3> stone_in_air;
  };
  const Case cases[] = {
      {"stone edge contact", {{3, 3, 3}, {4, 4, 3}}},
      {"stone corner contact", {{3, 3, 3}, {4, 4, 4}}},
      {"stone edge contact, long", {{3, 3, 2}, {4, 4, 2}, {3, 3, 3}, {4, 4, 3}}},
  };
  for (const Case& c : cases) {
    VoxelGrid raw(8, 8, 8, true);
    raw.FillCube(1, 1, 1, 6, false);
    // Hang the stone from the wall so it is not floating rock: a column to y = 7.
    for (const glm::ivec3& v : c.stone_in_air) {
      for (int y = v.y; y < 8; ++y) raw.Set(v.x, y, v.z, true);
    }
    const auto r = SurfaceOf(raw, {1, 1, 1});
    const MeshReport report = ValidateMesh(r.mesh.ToMesh());
    EXPECT_TRUE(report.closed_manifold())
        << c.name << ": non-manifold edges " << report.nonmanifold_edges << ", vertices "
        << report.nonmanifold_vertices << ", open " << report.open_edges;
  }
  {
    // Air cells meeting along an edge inside the rock, joined through a corridor.
    const auto r = SurfaceOf(EdgeContactWithCorridor(), {1, 1, 1});
    const MeshReport report = ValidateMesh(r.mesh.ToMesh());
    EXPECT_TRUE(report.closed_manifold())
        << "air edge contact: non-manifold edges " << report.nonmanifold_edges;
    EXPECT_GT(r.stats.alternating_edge_splits, 0u);
  }
}

}  // namespace
}  // namespace cave
