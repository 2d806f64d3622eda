// The chunk pipeline of chunk_generator.h split into its phases, over scratch buffers
// that one thread reuses from chunk to chunk (no per-chunk heap churn once the buffers
// have grown to a chunk's needs).
//
// Phases, in order (each requires the previous one on the same chunk):
//   Classify        the raw classification of the chunk grown by the halo
//   Cleanup         both component passes (component_cleanup.h)
//   OctreeAndFaces  the chunk's boundary faces (as its octree with band refinement and
//                   the air flood fill give them: chunk_faces.h)
//   Mesh            margin faces and the patched lattice mesh
//   SmoothAndNormals  Laplacian smoothing, projection onto the field's surface (if the
//                   spec's surface_projection; surface_projection.h) and vertex normals
//                   of the extended mesh
//   EncodeAndHash   the chunk's own triangles, canonical numbering, encoding and hash
// A chunk without faces skips Mesh and SmoothAndNormals (has_faces() is false);
// EncodeAndHash then hashes the empty mesh.
//
// Google Benchmark programs (tests/bench/chunk_phase_bench.cpp) time one phase by
// copying a pipeline that has run the phases before it.
//
// Thread safety: one pipeline per thread; the field may be shared.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/chunk/chunk_faces.h"
#include "common/chunk/chunk_generator.h"
#include "common/chunk/coarse_band.h"
#include "common/chunk/surface_projection.h"
#include "common/mesh/mesh.h"
#include "common/octree/voxel_grid.h"
#include "common/surface/boundary_face.h"
#include "common/surface/boundary_mesh.h"
#include "common/surface/laplacian_smoothing.h"
#include "common/surface/lattice_mesh.h"
#include "common/surface/vertex_normals.h"
#include "common/world/world_field.h"

namespace cave {

class ChunkPipeline {
 public:
  // Keeps a reference to `field`, which must outlive the pipeline.
  explicit ChunkPipeline(const WorldField& field) { Bind(field); }
  // Serves `field` from now on (the buffers stay).
  void Bind(const WorldField& field);

  // Starts chunk `key` (any level, served from the bound level-0 field's AtLevel)
  // with the given coarser mask (coarse_band.h; 0 = no coarser neighbour): resets the
  // result and classifies its window. Precondition (asserted): 0 <= level <= kMaxLevel,
  // and level < kMaxLevel if coarser_mask != 0.
  void Classify(const ChunkKey& key, uint32_t coarser_mask = 0);
  void Cleanup();
  void OctreeAndFaces();
  bool has_faces() const { return own_faces_ > 0; }
  void Mesh();
  void SmoothAndNormals();
  void EncodeAndHash();

  // All phases with their wall and CPU seconds recorded in the result's stats.
  void Run(const ChunkKey& key, uint32_t coarser_mask = 0);

  // The chunk after EncodeAndHash (moved out: call once per chunk).
  GeneratedChunk TakeResult() { return std::move(result_); }
  const GeneratedChunk& result() const { return result_; }
  // The final classification (after Cleanup) and where its voxel (0, 0, 0) lies. When
  // the chunk's own raw voxels are all stone (and S >= H), Cleanup leaves the window as
  // classified: those voxels are final and the chunk has no face.
  const VoxelGrid& window() const { return window_; }
  const glm::ivec3& window_origin() const { return origin_; }

 private:
  const VoxelGrid* band() const { return mask_ != 0 ? &band_ : nullptr; }
  // Next to a coarser chunk: a band vertex's rings (smoothing, normals, and with surface
  // projection one more: the band width W, coarse_band.h), counted in coarse voxels,
  // reach 2W fine voxels from the chunk, inside the band or out of it, where the band's
  // edge is patched against finer faces. So the chunk keeps its finest leaves 2W deep and
  // its margin shell takes every voxel out to 2W (chunk_faces.h); its neighbours next to
  // the same coarser chunk do the same. (With M deep only, neighbours disagreed on a few
  // normals near the band's edge; ValidateRegion counts such normal_mismatches.)
  bool deep() const { return mask_ != 0; }

  const WorldField* field_;  // level 0
  int size_, margin_, halo_;
  int band_width_;   // CoarseBandWidth
  bool projection_;  // the spec's surface_projection
  int reach_ = 0;    // the window is the chunk grown by reach_
  ChunkKey key_;
  uint32_t mask_ = 0;
  VoxelGrid band_;  // the coarse band over the window, when mask_ != 0
  CoarseBandScratch band_scratch_;
  glm::ivec3 chunk_lo_{0}, origin_{0};
  VoxelGrid window_;
  ChunkFaceScratch face_scratch_;
  std::vector<BoundaryFace> faces_;
  size_t own_faces_ = 0;
  std::vector<uint32_t> triangle_face_;
  BoundaryMeshScratch mesh_scratch_;
  LatticeMesh lattice_;
  cave::Mesh mesh_;
  AdjacencyScratch adjacency_scratch_;
  VertexAdjacency adjacency_;
  std::vector<glm::dvec3> smooth_next_;
  NormalsScratch normals_scratch_;
  std::vector<glm::dvec3> normals_;
  // Projection (surface_projection.h) of the chunk's level's vertices (0) and of the
  // coarser chunk's (1): their vertex indices, lattice points, normals and results.
  struct ProjectGroup {
    std::vector<uint32_t> vertices;
    std::vector<glm::dvec3> q, n, out;
  };
  ProjectGroup project_group_[2];
  ProjectionScratch projection_scratch_[2];
  std::vector<uint8_t> project_;  // per vertex: needed by the chunk's output
  std::vector<uint32_t> remap_, used_;
  GeneratedChunk result_;
};

}  // namespace cave
