// One chunk of the world, generated alone: a pure function of (world spec, generator
// version, chunk key). DESIGN.md's pipeline:
//
//  1. classify the chunk grown by the halo (world_field.h: whole blocks from bounds);
//  2. clean up: flip stone components under H voxels across, then air components
//     (component_cleanup.h), each chunk deciding exactly what a global pass would;
//  3. the chunk's octree as in the single model (root = chunk, bottom-up insertion
//     with merge and trim), with the nodes within B = K + 2 voxels of the chunk's faces
//     kept at the finest level;
//  4. boundary faces by the air flood fill; a face on the chunk's boundary belongs to
//     the chunk holding its air voxel;
//  5. the surface mesh, patched and manifold (boundary_mesh.h), over the chunk plus a
//     margin M = K + 2 of unit faces taken from the shared classification, so that the
//     K smoothing rings and the normals of every border vertex are computed from the
//     same neighbourhood, in the same order, in every chunk that holds it;
//  6. Laplacian smoothing (K passes) and normals on that extended mesh;
//  7. the chunk's own triangles, positions in world fixed point made chunk-relative.
//
// The halo: the mesh needs the final classification over the chunk grown by M + 1; the
// air pass needs the stone pass's result H further out, and that the raw classification
// another H further: the chunk is classified grown by M + 1 + 2H.
//
// Thread safety: pure; any number of chunks may be generated at once from one field.
#pragma once

#include <cstdint>
#include <string>

#include "common/chunk/chunk_key.h"
#include "common/chunk/chunk_mesh.h"
#include "common/chunk/component_cleanup.h"
#include "common/octree/voxel_grid.h"
#include "common/world/world_field.h"

namespace cave {

// Seconds spent in each phase of chunk_pipeline.h.
struct PhaseSeconds {
  double classify = 0, cleanup = 0, octree = 0, mesh = 0, smooth = 0, encode = 0;

  double Total() const { return classify + cleanup + octree + mesh + smooth + encode; }
  PhaseSeconds& operator+=(const PhaseSeconds& o);
};

struct ChunkStats {
  ClassifyStats classify;
  CleanupStats stone_pass, air_pass;
  uint64_t faces = 0;
  uint64_t tjunctions_split = 0;
  uint64_t triangles = 0;
  // Wall-clock seconds (steady clock) and CPU seconds of the generating thread
  // (CLOCK_THREAD_CPUTIME_ID, which a busy machine does not inflate) per phase.
  PhaseSeconds wall, cpu;
};

struct GeneratedChunk {
  ChunkMesh mesh;             // mesh.key carries the level
  uint32_t coarser_mask = 0;  // the coarser neighbours it was made for (coarse_band.h)
  std::string bytes;          // EncodeChunk(mesh, kGeneratorVersion): the canonical encoding
  uint64_t hash = 0;          // HashBytes(bytes)
  ChunkStats stats;
};

// Chunk `key` at its level, next to the coarser neighbours of `coarser_mask` (chunk_key.h
// neighbour bits; coarse_band.h). `field` is the world's level-0 field.
// Preconditions (asserted): as ChunkPipeline::Classify.
GeneratedChunk GenerateChunk(const WorldField& field, const ChunkKey& key,
                             uint32_t coarser_mask = 0);

// The final classification (after both cleanup passes) of the chunk's own voxels: what
// the chunk's octree is built from. For tests and tools.
VoxelGrid FinalChunkClassification(const WorldField& field, const ChunkKey& key);

// The chunk that holds world voxel v.
ChunkKey ChunkOfVoxel(const glm::ivec3& v, int chunk_size);

}  // namespace cave
