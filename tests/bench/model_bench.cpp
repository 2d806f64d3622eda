// Model generation by depth (thesis chapter 3) and the chapter 4 stages per triangle:
// patching (boundary mesh with T-junction search and splitting),
// Laplacian smoothing and vertex normals. Run:
//   build/release/bin/model_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "common/model/cave_model.h"
#include "common/octree/flood_fill.h"
#include "common/octree/octree_builder.h"
#include "common/surface/boundary_face.h"
#include "common/surface/boundary_mesh.h"
#include "common/surface/laplacian_smoothing.h"
#include "common/surface/vertex_normals.h"

namespace cave {
namespace {

void BM_GenerateModel(benchmark::State& state) {
  ModelParams p;
  p.depth = static_cast<int>(state.range(0));
  p.count_floating_rock = false;  // only what the pipeline itself needs
  uint64_t triangles = 0;
  for (auto _ : state) {
    const CaveModel m = GenerateModel(p);
    triangles = m.stats.triangles;
    benchmark::DoNotOptimize(m.mesh.positions.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["voxels/s"] =
      benchmark::Counter(static_cast<double>(uint64_t{1} << (3 * (p.depth - 1))),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GenerateModel)->DenseRange(5, 8)->Unit(benchmark::kMillisecond);

// The inputs of the surface stages for the default model at a depth.
struct SurfaceInput {
  VoxelGrid grid;
  std::vector<BoundaryFace> faces;
};

SurfaceInput MakeSurfaceInput(int depth) {
  ModelParams p;
  p.depth = depth;
  const CaveModel m = GenerateModel(p);
  const int n = 1 << (depth - 1);
  // Rebuild the tree from the final classification to get the same faces.
  const VoxelGrid& g = m.classification;
  Octree tree = BuildOctree(
      depth, [&](int x, int y, int z) { return g.Get(x, y, z); }, false, nullptr);
  FloodFillAir(&tree, NearestAirLeaf(tree, glm::ivec3(n / 2)));
  return {g, CollectBoundaryFaces(tree, glm::ivec3(0))};
}

void BM_PatchedBoundaryMesh(benchmark::State& state) {
  const SurfaceInput in = MakeSurfaceInput(static_cast<int>(state.range(0)));
  size_t triangles = 0;
  for (auto _ : state) {
    const LatticeMesh mesh =
        BuildBoundaryMesh(in.faces, Occupancy{&in.grid, glm::ivec3(0)}, true, nullptr);
    triangles = mesh.triangles.size();
    benchmark::DoNotOptimize(mesh.triangles.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * triangles));
}
BENCHMARK(BM_PatchedBoundaryMesh)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_SmoothAndNormals(benchmark::State& state) {
  const SurfaceInput in = MakeSurfaceInput(static_cast<int>(state.range(0)));
  const Mesh blocky =
      BuildBoundaryMesh(in.faces, Occupancy{&in.grid, glm::ivec3(0)}, true, nullptr).ToMesh();
  const bool normals_only = state.range(1) == 1;
  for (auto _ : state) {
    Mesh m = blocky;
    if (normals_only) {
      m.normals = ComputeVertexNormals(m);
    } else {
      const VertexAdjacency adj = BuildAdjacency(m.triangles, m.positions.size());
      LaplacianSmooth(adj, 0.5, 4, &m.positions);
    }
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * blocky.triangles.size()));
  state.SetLabel(normals_only ? "normals" : "adjacency + 4 smoothing passes");
}
BENCHMARK(BM_SmoothAndNormals)
    ->Args({7, 0})
    ->Args({7, 1})
    ->Args({8, 0})
    ->Args({8, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cave
