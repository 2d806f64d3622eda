#include "common/model/cave_model.h"

#include <cassert>
#include <chrono>
#include <cmath>

#include "common/model/distribution_function.h"
#include "common/octree/flood_fill.h"
#include "common/octree/octree_builder.h"
#include "common/surface/boundary_face.h"
#include "common/surface/boundary_mesh.h"
#include "common/surface/laplacian_smoothing.h"

namespace cave {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Foundation MakeFoundation(FoundationKind kind, int n) {
  const double h = 0.5 * n;
  Foundation f;
  if (kind == FoundationKind::kSphere) {
    f.shapes.push_back(Sphere{glm::dvec3(h), h});
  } else {
    f.shapes.push_back(Box{glm::dvec3(h), glm::dvec3(h)});
  }
  return f;
}

}  // namespace

Status CheckModelParams(const ModelParams& p) {
  if (p.depth < 2 || p.depth > 10) return Unexpected("depth must be between 2 and 10");
  if (!(p.noise.frequency > 0.0) || !std::isfinite(p.noise.frequency) ||
      p.noise.frequency > 1024.0) {
    return Unexpected("frequency must be a finite number in (0, 1024]");
  }
  if (p.noise.octaves < 1 || p.noise.octaves > 16)
    return Unexpected("octaves must be between 1 and 16");
  if (!(p.bias > 0.0 && p.bias < 1.0)) return Unexpected("bias must lie strictly between 0 and 1");
  if (p.smooth_iterations < 0 || p.smooth_iterations > 1000) {
    return Unexpected("smooth iterations must be between 0 and 1000");
  }
  if (!(p.lambda >= 0.0 && p.lambda <= 1.0)) return Unexpected("lambda must lie in [0, 1]");
  return OkStatus();
}

CaveModel GenerateModel(const ModelParams& params) {
  assert(CheckModelParams(params));
  const auto start = std::chrono::steady_clock::now();
  CaveModel model;
  ModelStats& st = model.stats;
  const int n = 1 << (params.depth - 1);
  st.depth = params.depth;
  st.voxels = static_cast<uint64_t>(n) * n * n;

  // 3.1 + 3.2: classify on demand while building the octree from the stone seed.
  const Foundation foundation = MakeFoundation(params.foundation, n);
  std::optional<SpeleothemField> speleothems;
  if (params.speleothems) {
    // One virtual height map over the model's footprint; the wall is searched over its
    // whole height (5.1).
    speleothems.emplace(*params.speleothems, foundation, WallLevel(params.bias), glm::ivec2(0),
                        glm::ivec2(n), 0, n);
    st.stalactites = speleothems->stalactites().size();
  }
  const DistributionFunction dist(foundation, params.noise, params.bias, 1.0 / n,
                                  speleothems ? &*speleothems : nullptr);
  SampleCounters counters;
  const VoxelClassifier classify = [&](int x, int y, int z) {
    return dist.IsStone(glm::dvec3(x + 0.5, y + 0.5, z + 0.5), &counters);
  };
  auto t0 = std::chrono::steady_clock::now();
  OctreeBuildStats build;
  Octree tree = BuildOctree(params.depth, classify, params.count_floating_rock, &build);
  st.seconds_octree = SecondsSince(t0);
  st.samples = build.samples;
  st.noise_samples = counters.noise;  // includes diagnostic samples' noise
  st.floating_rock_voxels_removed = build.floating_rock_voxels_removed;

  // 3.3: air flood fill from the air leaf nearest the foundation's core.
  t0 = std::chrono::steady_clock::now();
  const uint32_t seed = NearestAirLeaf(tree, glm::ivec3(n / 2));
  const FloodFillStats fill = FloodFillAir(&tree, seed);
  st.seconds_fill = SecondsSince(t0);
  st.has_cave = fill.seeded;
  st.octree_lookups = fill.octree_lookups;
  st.air_pocket_voxels_filled = fill.air_pocket_voxels_filled;
  st.inside_boundary_nodes = fill.inside_boundary_nodes;
  st.outside_boundary_nodes = fill.outside_boundary_nodes;
  st.boundary_faces = fill.boundary_faces;
  st.octree_nodes = tree.CountNodes();
  st.leaf_nodes = tree.Leaves().size();
  if (!fill.seeded) {
    // No air at all: the whole model is rock.
    model.classification = VoxelGrid(n, n, n, true);
    st.seconds = SecondsSince(start);
    return model;
  }
  model.classification = Rasterize(tree);

  // 3.3 + 4.2: boundary faces to a conforming, manifold mesh.
  t0 = std::chrono::steady_clock::now();
  const std::vector<BoundaryFace> faces = CollectBoundaryFaces(tree, glm::ivec3(0));
  st.boundary_face_area = TotalArea(faces);
  BoundaryMeshStats mesh_stats;
  const LatticeMesh lattice = BuildBoundaryMesh(
      faces, Occupancy{&model.classification, glm::ivec3(0)}, params.patch, &mesh_stats);
  st.triangles_before_patch = mesh_stats.triangles_before_patch;
  st.tjunctions_split = mesh_stats.tjunctions_split;
  st.alternating_edge_splits = mesh_stats.alternating_edge_splits;
  model.blocky = lattice.ToMesh();
  st.seconds_mesh = SecondsSince(t0);

  // 4.1 + 4.3: smoothing and normals.
  t0 = std::chrono::steady_clock::now();
  model.mesh = model.blocky;
  const VertexAdjacency adjacency =
      BuildAdjacency(model.mesh.triangles, model.mesh.positions.size());
  LaplacianSmooth(adjacency, params.lambda, params.smooth_iterations, &model.mesh.positions);
  model.mesh.normals = ComputeVertexNormals(model.mesh, params.normals);
  st.seconds_smooth = SecondsSince(t0);

  st.vertices = model.mesh.positions.size();
  st.triangles = model.mesh.triangles.size();
  st.seconds = SecondsSince(start);
  return model;
}

}  // namespace cave
