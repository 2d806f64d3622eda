// The coarse band of a chunk next to coarser chunks: how a level-l chunk meets a
// level-(l + 1) neighbour without a crack (DESIGN.md, Levels of detail).
//
// The rule: the finer side adapts, the coarser side never knows. Near a coarser
// neighbour a level-l chunk F takes the neighbour's own final classification, and the
// leaves of its octree there are exactly the neighbour's voxels (aligned 2^3 cubes of
// F's voxels), so F's surface within reach of the shared border is the coarser chunk's
// surface, scaled by 2. Scaling by a power of two commutes with every floating-point
// step after it (Laplacian sums and averages, normals, the fixed-point rounding), and the
// lattice-key order the smoothing and normals sum in is kept, so both chunks compute
// every shared vertex to the same bits: the coarse chunk's bytes do not depend on its
// neighbours, and a fine chunk's depend only on which neighbours are coarser (its
// coarser mask, chunk_key.h's 26 neighbour bits). Inside F the band's 2^3 leaves meet
// F's unit leaves like any two octree nodes of different size: the T-junction patch of
// thesis 4.2 (boundary_mesh.h) makes that conforming.
//
// The band: the level-(l + 1) voxels within `width` (Chebyshev, in coarse voxels) of a
// coarser neighbour's box, or inside it. width = M = K + 2 coarse voxels: the smoothing
// rings and normals of every vertex on the shared border, counted in the coarser
// chunk's voxels, stay inside it. With surface projection (surface_projection.h) a
// border vertex's final normal reads its neighbours' projected positions, which read
// their own smoothed normals: one ring more, width M + 1 (CoarseBandWidth). The band's
// inner edge is where the T-junction patch changes the coarser chunk's topology, so the
// rings must end one voxel short of it. The thesis's octree has no such band (its nodes come
// from one classification); this is where the pipeline departs from chapter 3 to join
// levels.
//
// The rule is a function of world geometry (distance to the coarser chunks), so two
// fine chunks agree wherever both see the band. It needs every coarser chunk within
// reach of a chunk's mesh to be one of its 26 neighbours: in a 2:1 balanced cover a
// coarser chunk that does not touch a chunk is at least chunk_size voxels away, so
// LodSupported() requires the deep margin of a banded chunk plus the band, 4W + 1 voxels
// (W the band width), to be less than chunk_size: 21 < 32 for the default world. (At
// chunk_size 16 with W = 5, two fine chunks next to different coarser chunks disagreed
// on a normal now and then: ValidateRegion's normal_mismatches.)
//
// Thread safety: pure over caller-owned data (the field is thread-safe).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "common/base/expected.h"
#include "common/chunk/chunk_key.h"
#include "common/octree/voxel_grid.h"
#include "common/world/world_field.h"

namespace cave {

// Whether worlds of `spec` can be served in mixed-level covers (see above); the reason
// if not. Uniform-level chunks work for every spec.
Status LodSupported(const WorldSpec& spec);

// The band's width in coarse voxels for worlds of `spec`: smooth_iterations + 2, plus 1
// with surface_projection (see above).
int CoarseBandWidth(const WorldSpec& spec);

// Reused buffers of ApplyCoarseBand (one per thread).
struct CoarseBandScratch {
  VoxelGrid coarse;  // the coarser level's final classification
};

// For chunk `key` (level l < kMaxLevel) with `coarser_mask` != 0, over its window
// [origin, origin + window->size) of level-l voxels holding its final classification:
// sets *band to the window's voxels in the coarse band (bit set = in the band; resized
// to the window) and overwrites each of them in *window with the final classification
// of the level-(l + 1) voxel holding it, computed from `field`'s level l + 1 (classified
// and cleaned up exactly as the coarser chunk does, cleanup extent `halo`). `width` is
// the band's width in coarse voxels.
// Preconditions (asserted): origin is even (the window starts on the coarse lattice).
void ApplyCoarseBand(const WorldField& field, const ChunkKey& key, uint32_t coarser_mask,
                     int chunk_size, int width, int halo, const glm::ivec3& origin,
                     VoxelGrid* window, VoxelGrid* band, CoarseBandScratch* scratch,
                     ClassifyStats* stats);

// The final classification (both cleanup passes, component_cleanup.h, extent `halo`) of
// the box [lo, lo + size) of `field`'s voxels into *out (resized to size; voxel (0, 0,
// 0) is lo). A pure function of each voxel: the same values any chunk's window has.
void ClassifyFinal(const WorldField& field, const glm::ivec3& lo, const glm::ivec3& size, int halo,
                   VoxelGrid* out, ClassifyStats* stats);

}  // namespace cave
