#include "common/surface/laplacian_smoothing.h"

#include <bit>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "common/noise/prng.h"
#include "common/surface/vertex_normals.h"
#include "tests/common/surface/surface_test_util.h"

namespace cave {
namespace {

using testing::SurfaceOf;

Mesh RandomCaveMesh(Prng& rng, int n, int stone_percent) {
  VoxelGrid raw(n, n, n, false);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) raw.Set(x, y, z, rng.Below(100) < uint64_t(stone_percent));
  raw.FillCube(n / 2 - 1, n / 2 - 1, n / 2 - 1, 2, false);
  return SurfaceOf(raw, {n / 2, n / 2, n / 2}).mesh.ToMesh();
}

// The adjacency by definition: every vertex's edge partners, as ordered sets.
std::vector<std::set<uint32_t>> NaiveAdjacency(const std::vector<Triangle>& triangles, size_t n) {
  std::vector<std::set<uint32_t>> out(n);
  for (const Triangle& t : triangles)
    for (int i = 0; i < 3; ++i) {
      out[t[i]].insert(t[(i + 1) % 3]);
      out[t[i]].insert(t[(i + 2) % 3]);
    }
  return out;
}

void ExpectAdjacencyIs(const VertexAdjacency& adj, const std::vector<std::set<uint32_t>>& want) {
  ASSERT_EQ(adj.offsets.size(), want.size() + 1);
  EXPECT_EQ(adj.offsets.front(), 0u);
  EXPECT_EQ(adj.offsets.back(), adj.neighbours.size());
  for (size_t v = 0; v < want.size(); ++v) {
    const std::vector<uint32_t> got(adj.neighbours.begin() + adj.offsets[v],
                                    adj.neighbours.begin() + adj.offsets[v + 1]);
    EXPECT_EQ(got, std::vector<uint32_t>(want[v].begin(), want[v].end())) << "vertex " << v;
  }
}

bool SameBits(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::dvec3)) == 0);
}

TEST(LaplacianSmoothing, AdjacencyIsTheSortedSetOfEdgePartners) {
  // Closed cave surfaces, and a hand-made fan with an open rim, a vertex shared by two
  // fans only at a point, a degenerate triangle and an isolated vertex (high-valence
  // buckets take the large-bucket path).
  Prng rng(3);
  AdjacencyScratch scratch;
  VertexAdjacency reused;
  for (int trial = 0; trial < 8; ++trial) {
    const Mesh m = RandomCaveMesh(rng, trial % 2 == 0 ? 8 : 16, 30 + 5 * trial);
    const auto want = NaiveAdjacency(m.triangles, m.positions.size());
    ExpectAdjacencyIs(BuildAdjacency(m.triangles, m.positions.size()), want);
    BuildAdjacency(m.triangles, m.positions.size(), &scratch, &reused);
    ExpectAdjacencyIs(reused, want);
  }
  std::vector<Triangle> fan;
  for (uint32_t i = 1; i <= 40; ++i) fan.push_back({0, i, i + 1});   // valence 41 at 0
  for (uint32_t i = 42; i < 45; ++i) fan.push_back({41, i, i + 1});  // shares 41 only
  fan.push_back({45, 45, 2});                                        // degenerate
  const size_t n = 47;                                               // 46 is isolated
  const auto want = NaiveAdjacency(fan, n);
  ExpectAdjacencyIs(BuildAdjacency(fan, n), want);
  BuildAdjacency(fan, n, &scratch, &reused);
  ExpectAdjacencyIs(reused, want);
}

TEST(LaplacianSmoothing, ScratchOverloadsGiveTheSameBits) {
  // Smoothing and normals through caller-kept buffers, reused from mesh to mesh, give
  // the bits of the allocating calls.
  Prng rng(11);
  AdjacencyScratch adjacency_scratch;
  VertexAdjacency adjacency;
  std::vector<glm::dvec3> next, normals;
  NormalsScratch normals_scratch;
  for (int trial = 0; trial < 6; ++trial) {
    Mesh fresh = RandomCaveMesh(rng, trial % 2 == 0 ? 16 : 8, 35 + 4 * trial);
    Mesh reused = fresh;
    LaplacianSmooth(BuildAdjacency(fresh.triangles, fresh.positions.size()), 0.4, 3,
                    &fresh.positions);
    BuildAdjacency(reused.triangles, reused.positions.size(), &adjacency_scratch, &adjacency);
    LaplacianSmooth(adjacency, 0.4, 3, &reused.positions, &next);
    EXPECT_TRUE(SameBits(reused.positions, fresh.positions)) << "trial " << trial;
    for (NormalWeighting w : {NormalWeighting::kInverseArea, NormalWeighting::kArea}) {
      ComputeVertexNormals(reused, w, &normals_scratch, &normals);
      EXPECT_TRUE(SameBits(normals, ComputeVertexNormals(fresh, w))) << "trial " << trial;
      // New positions over the same triangles: the kept order gives the fresh bits.
      Mesh moved = reused;
      for (glm::dvec3& p : moved.positions) p += glm::dvec3(0.01 * p.y, -0.02 * p.z, 0.015 * p.x);
      RecomputeVertexNormals(moved.positions, w, normals_scratch, &normals);
      EXPECT_TRUE(SameBits(normals, ComputeVertexNormals(moved, w))) << "trial " << trial;
      EXPECT_FALSE(SameBits(normals, ComputeVertexNormals(fresh, w))) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace cave
