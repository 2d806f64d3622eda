// The boundary faces of one chunk (chunk_generator.h steps 3-4), computed from the final
// classification with word operations instead of by building the octree and running the
// air flood fill on it; the result is the same list, face for face.
//
// Why the same: the chunk's octree (bottom-up insertion with merge, trim, then every
// leaf not inside the interior box [B, S - B)^3 split down to unit voxels) has as leaves
// exactly the largest aligned cubes that hold one material and lie inside the interior
// (unit voxels elsewhere): merging keeps a cube whole iff it is all stone, trimming
// leaves a cube whole iff it has no stone, and both properties, like lying inside the
// interior, hold for every sub-cube of a cube that has them. Every air leaf seeds the
// flood fill, so it visits every air leaf, and for each air leaf A and face-neighbour
// stone leaf T the fill gives the face to the smaller of the two, to T on a tie
// (flood_fill.h, Fig. 3.18); air leaves on the chunk's boundary are unit voxels and own
// their faces against outside stone. So: for every unit face between an air voxel of
// the chunk and a stone voxel, the owner is the smaller of the two voxels' leaves (the
// stone one on a tie), and the face is the owner's whole face on that side, emitted
// once, at the owner's lowest corner. Tests compare with the octree path.
//
// Thread safety: pure over caller-owned data.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/octree/voxel_grid.h"
#include "common/surface/boundary_face.h"

namespace cave {

// Reused buffers of ChunkOwnFaces (one per thread).
struct ChunkFaceScratch {
  VoxelGrid padded;                               // the chunk grown by one voxel
  VoxelGrid coarse;                               // the coarse band, padded alike
  std::vector<std::vector<uint8_t>> homogeneous;  // per level: 1 stone, 2 air, 0 mixed
};

// Replaces *faces with the faces the chunk owns, sorted (CollectBoundaryFaces order), in
// lattice coordinates. `window` is the final classification, its voxel (0, 0, 0) at
// lattice `origin`; it must hold the chunk [chunk_lo, chunk_lo + size) grown by one
// voxel (asserted). `size` is a power of two, `band` >= 1 the finest band B.
// With `coarse_band` (a grid like `window`, coarse_band.h; chunk_lo even), the leaves in
// the band are exactly its aligned 2^3 cubes, no interior leaf meets it, and a face
// between two band voxels across the chunk's face is their whole 2 x 2 face.
void ChunkOwnFaces(const VoxelGrid& window, const glm::ivec3& origin, const glm::ivec3& chunk_lo,
                   int size, int band, ChunkFaceScratch* scratch, std::vector<BoundaryFace>* faces,
                   const VoxelGrid* coarse_band = nullptr);

// Appends the unit faces of the margin shell: every air voxel of the chunk grown by
// `margin`, outside the chunk, against each stone neighbour (what the neighbouring
// chunks have in their finest band). Order: voxels in (z, y, x) order, then axis x, y,
// z, then the - side before the + side. The window must hold the chunk grown by
// margin + 1 (asserted).
// With `coarse_band` (chunk_lo even), the shell also takes the band's voxels out to
// 2 * margin from the chunk (the coarser chunks' finest band, counted in their voxels),
// and a face between two band voxels is their whole 2 x 2 face, emitted once; the window
// must then hold the chunk grown by 2 * margin + 1. With `deep` (and a coarse band) the
// voxels outside the band are taken out to 2 * margin as well: the rings of a band
// vertex, counted in coarse voxels, can leave the band and reach that far (the
// neighbouring chunk, which has the same band, keeps its finest leaves that deep too).
void AddMarginFaces(const VoxelGrid& window, const glm::ivec3& origin, const glm::ivec3& chunk_lo,
                    int size, int margin, std::vector<BoundaryFace>* faces,
                    const VoxelGrid* coarse_band = nullptr, bool deep = false);

}  // namespace cave
