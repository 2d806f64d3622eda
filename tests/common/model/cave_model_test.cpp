// The surface corpus: seeds x sphere and box x depths 5-7 x lambda in
// {0.25, 0.5, 1} x with and without stalactites: closed, oriented, conforming
// 2-manifolds whose normals face the air.
#include "common/model/cave_model.h"

#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "common/mesh/mesh_validation.h"
#include "common/speleothem/speleothem_params.h"
#include "common/surface/laplacian_smoothing.h"

namespace cave {
namespace {

std::string Describe(const ModelParams& p) {
  return std::string(p.foundation == FoundationKind::kSphere ? "sphere" : "box") + " depth " +
         std::to_string(p.depth) + " seed " + std::to_string(p.noise.seed) + " lambda " +
         std::to_string(p.lambda) + (p.speleothems ? " stalactites" : "");
}

void ExpectClosedManifold(const Mesh& mesh, const std::string& what) {
  const MeshReport r = ValidateMesh(mesh);
  EXPECT_TRUE(r.closed_manifold())
      << what << ": open " << r.open_edges << ", non-manifold edges " << r.nonmanifold_edges
      << ", non-manifold vertices " << r.nonmanifold_vertices << ", inconsistent "
      << r.inconsistent_edges << ", degenerate " << r.degenerate_triangles << ", duplicate "
      << r.duplicate_triangles;
  // One air region inside one connected rock: one closed surface of some genus.
  EXPECT_EQ(r.components.size(), 1u) << what;
  EXPECT_EQ(r.impossible_euler_components, 0u) << what;
  EXPECT_LE(r.euler_characteristic, 2) << what;
  EXPECT_EQ(r.euler_characteristic % 2, 0) << what;
}

// Front faces toward the air, checked exactly on the blocky surface: just in front of
// every triangle is air, just behind it is stone.
size_t CountMisorientedTriangles(const Mesh& blocky, const VoxelGrid& g) {
  size_t bad = 0;
  for (const Triangle& t : blocky.triangles) {
    const glm::dvec3 a = blocky.positions[t[0]], b = blocky.positions[t[1]],
                     c = blocky.positions[t[2]];
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const glm::dvec3 centre = (a + b + c) / 3.0;
    const glm::ivec3 front(glm::floor(centre + 0.25 * n)), back(glm::floor(centre - 0.25 * n));
    if (g.GetOrStone(front.x, front.y, front.z) || !g.GetOrStone(back.x, back.y, back.z)) ++bad;
  }
  return bad;
}

TEST(CaveModelCorpus, EveryModelIsAClosedManifoldFacingTheAir) {
  for (uint64_t seed : {1u, 7u, 4242u}) {
    for (FoundationKind foundation : {FoundationKind::kSphere, FoundationKind::kBox}) {
      for (int depth : {5, 6, 7}) {
        for (bool stalactites : {false, true}) {
          ModelParams p;
          p.foundation = foundation;
          p.depth = depth;
          p.noise.seed = seed;
          if (stalactites) p.speleothems = DefaultSpeleothemParams(1 << (depth - 1), seed);
          const CaveModel model = GenerateModel(p);
          const std::string what = Describe(p);
          ASSERT_TRUE(model.stats.has_cave) << what;
          ExpectClosedManifold(model.blocky, what + " blocky");
          EXPECT_EQ(CountTJunctions(model.blocky).value_or(1), 0u) << what;
          EXPECT_EQ(CountMisorientedTriangles(model.blocky, model.classification), 0u) << what;
          const double air =
              static_cast<double>(model.classification.size() - model.classification.CountStone());
          EXPECT_DOUBLE_EQ(-SignedVolume(model.blocky), air) << what;

          // Smooth the same surface with each lambda of the corpus.
          const VertexAdjacency adj =
              BuildAdjacency(model.blocky.triangles, model.blocky.positions.size());
          for (double lambda : {0.25, 0.5, 1.0}) {
            Mesh smooth = model.blocky;
            LaplacianSmooth(adj, lambda, p.smooth_iterations, &smooth.positions);
            p.lambda = lambda;
            ExpectClosedManifold(smooth, Describe(p));
            // Smoothing moves the wall a little (rounding off rock bumps and formations
            // alike) but keeps the cave enclosed by fronts.
            const double volume = -SignedVolume(smooth);
            EXPECT_NEAR(volume / air, 1.0, 0.2) << Describe(p);
          }
          // The model's own normals agree with its triangles' fronts.
          size_t agree = 0;
          std::vector<glm::dvec3> face_sum(model.mesh.positions.size(), glm::dvec3(0.0));
          for (const Triangle& t : model.mesh.triangles) {
            const glm::dvec3 n =
                glm::cross(model.mesh.positions[t[1]] - model.mesh.positions[t[0]],
                           model.mesh.positions[t[2]] - model.mesh.positions[t[0]]);
            for (uint32_t v : t) face_sum[v] += n;
          }
          for (size_t v = 0; v < face_sum.size(); ++v) {
            agree += glm::dot(face_sum[v], model.mesh.normals[v]) > 0.0;
          }
          EXPECT_GT(agree, face_sum.size() * 99 / 100) << what;
        }
      }
    }
  }
}

TEST(CaveModel, StalactitesMeetingStalagmitesBecomeClosedColumns) {
  // Long formations (a large scale) reach their stalagmites: columns from floor to
  // ceiling, and the surface around them stays a closed manifold.
  ModelParams p;
  p.depth = 6;
  SpeleothemParams s;
  s.families = {{12, 3.0, 5.0, 20.0}};
  s.ratio = 1.5;
  s.seed = 3;
  p.speleothems = s;
  const CaveModel with = GenerateModel(p);
  p.speleothems.reset();
  const CaveModel without = GenerateModel(p);
  ExpectClosedManifold(with.blocky, "columns");
  ExpectClosedManifold(with.mesh, "columns smoothed");
  // The columns take volume from the cave. (They need not raise the genus: columns that
  // touch each other or a wall cut the air instead, and the flood fill keeps one side.)
  EXPECT_GT(with.classification.CountStone(), without.classification.CountStone());
  // Some voxel column of the model is stone from the floor's anchor to the ceiling's
  // through the middle height, where the cave without formations is air.
  const int n = 32, mid = n / 2;
  bool column = false;
  for (int z = 0; z < n && !column; ++z)
    for (int x = 0; x < n && !column; ++x)
      column = !without.classification.Get(x, mid, z) && with.classification.Get(x, mid, z) &&
               with.classification.Get(x, mid - 4, z) && with.classification.Get(x, mid + 4, z);
  EXPECT_TRUE(column);
}

TEST(CaveModelCorpus, UnpatchedSmoothingOpensCracks) {
  // The same checks must fail without crack patching (Fig. 4.1).
  for (int depth : {5, 6, 7}) {
    ModelParams p;
    p.depth = depth;
    p.patch = false;
    const CaveModel model = GenerateModel(p);
    const MeshReport r = ValidateMesh(model.mesh);
    EXPECT_GT(r.open_edges, 0u) << "depth " << depth;
    EXPECT_FALSE(r.closed_manifold());
    EXPECT_GT(CountTJunctions(model.blocky).value_or(0), 0u);
  }
}

TEST(CaveModelCorpus, PatchOverheadStaysWithinTenPercent) {
  // Table 4.1: the thesis added 3.7-7.9 % triangles at depths 5-9.
  for (int depth : {5, 6, 7}) {
    ModelParams p;
    p.depth = depth;
    const ModelStats s = GenerateModel(p).stats;
    const double overhead =
        static_cast<double>(s.triangles) / static_cast<double>(s.triangles_before_patch) - 1.0;
    EXPECT_GT(overhead, 0.0) << "depth " << depth;
    EXPECT_LE(overhead, 0.10) << "depth " << depth;
  }
}

TEST(CaveModel, IsDeterministicAndSeedDependent) {
  ModelParams p;
  p.depth = 6;
  const CaveModel a = GenerateModel(p), b = GenerateModel(p);
  ASSERT_EQ(a.mesh.positions.size(), b.mesh.positions.size());
  EXPECT_EQ(0, std::memcmp(a.mesh.positions.data(), b.mesh.positions.data(),
                           a.mesh.positions.size() * sizeof(glm::dvec3)));
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  p.noise.seed = 2;
  const CaveModel c = GenerateModel(p);
  EXPECT_NE(a.mesh.triangles, c.mesh.triangles);
}

TEST(CaveModel, RejectsBadParameters) {
  ModelParams p;
  p.depth = 11;
  EXPECT_FALSE(CheckModelParams(p).has_value());
  p = ModelParams{};
  p.bias = 1.0;
  EXPECT_FALSE(CheckModelParams(p).has_value());
  p = ModelParams{};
  p.noise.frequency = std::nan("");
  EXPECT_FALSE(CheckModelParams(p).has_value());
  p = ModelParams{};
  p.lambda = -0.1;
  EXPECT_FALSE(CheckModelParams(p).has_value());
  p = ModelParams{};
  p.noise.octaves = 0;
  EXPECT_FALSE(CheckModelParams(p).has_value());
  EXPECT_TRUE(CheckModelParams(ModelParams{}).has_value());
}

}  // namespace
}  // namespace cave
