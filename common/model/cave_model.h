// One cave model, unchunked: the whole pipeline of thesis chapters 3 and 4 in the
// thesis's own order (DESIGN.md, Faithfulness):
//   distribution function (3.1) -> bottom-up octree from the stone seed (3.2) ->
//   air flood fill and boundary faces (3.3) -> conforming, manifold surface mesh (4.2)
//   -> Laplacian smoothing (4.1) -> vertex normals (4.3).
//
// The model is the lattice cube [0, N)^3, N = 2^(depth - 1) (the root counts as depth
// 1, Table 3.8). The foundation fills it: a sphere of radius N/2 or a box of half-size
// N/2 at its centre. Noise is sampled at P / N, so `frequency` counts noise periods
// across the model.
//
// Thread safety: GenerateModel is pure and may run concurrently with itself.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/base/expected.h"
#include "common/mesh/mesh.h"
#include "common/noise/fractal_noise.h"
#include "common/octree/voxel_grid.h"
#include "common/speleothem/speleothem_params.h"
#include "common/surface/vertex_normals.h"

namespace cave {

enum class FoundationKind { kSphere, kBox };

struct ModelParams {
  FoundationKind foundation = FoundationKind::kSphere;
  int depth = 7;
  // Defaults chosen by eye against Figs. 3.24 and 3.31 (cut-away pictures of the depth 7
  // model): five octaves from six periods across the model give rough walls with a few
  // arches and some floating rock and pockets for the cleanups to remove; three periods
  // and four octaves gave a smooth ball.
  NoiseParams noise{NoiseKind::kPerlin, 1, 6.0, 5};
  double bias = 0.05;  // the setting of Tables 3.6-3.9
  int smooth_iterations = 4;
  double lambda = 0.5;  // the thesis's "typically 0.5" (4.1)
  bool patch = true;
  NormalWeighting normals = NormalWeighting::kInverseArea;
  // Stalactites and stalagmites (chapter 5) merged through the new distribution
  // function (Fig. 5.4); std::nullopt for none. DefaultSpeleothemParams gives believable
  // families for the model's size.
  std::optional<SpeleothemParams> speleothems;
  // Also classify the voxels the fill never sampled, to report floating rock.
  bool count_floating_rock = true;
};

// OkStatus if `params` are usable, else a failure saying what is wrong with them.
Status CheckModelParams(const ModelParams& params);

struct ModelStats {
  int depth = 0;
  uint64_t voxels = 0;
  uint64_t samples = 0;         // distribution-function evaluations (Table 3.8)
  uint64_t noise_samples = 0;   // of which needed noise
  uint64_t octree_lookups = 0;  // flood-fill point locations (cf. Table 3.9)
  uint64_t octree_nodes = 0;
  uint64_t leaf_nodes = 0;
  uint64_t inside_boundary_nodes = 0;
  uint64_t outside_boundary_nodes = 0;
  uint64_t floating_rock_voxels_removed = 0;
  uint64_t air_pocket_voxels_filled = 0;
  uint64_t boundary_faces = 0;
  uint64_t boundary_face_area = 0;
  uint64_t triangles_before_patch = 0;
  uint64_t tjunctions_split = 0;
  uint64_t alternating_edge_splits = 0;
  uint64_t stalactites = 0;  // placed in the virtual height map
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  bool has_cave = false;  // false if the air seed found no air (then the mesh is empty)
  double seconds_octree = 0, seconds_fill = 0, seconds_mesh = 0, seconds_smooth = 0;
  double seconds = 0;
};

struct CaveModel {
  Mesh mesh;                 // smoothed, with normals, in lattice units
  Mesh blocky;               // the same surface before smoothing (lattice positions)
  VoxelGrid classification;  // final classification after both cleanups
  ModelStats stats;
};

// Precondition: CheckModelParams(params) succeeds (asserted).
CaveModel GenerateModel(const ModelParams& params);

}  // namespace cave
