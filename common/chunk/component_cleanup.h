// The chunk-local replacement of the thesis's seed-connectivity cleanups (3.2 floating
// rock, 3.3 air pockets), from DESIGN.md "Making the thesis's global steps local":
// a 6-connected component of one material whose bounding box is under H voxels on
// every axis is flipped to the other material; stone components first, then air
// components on the result, mirroring the thesis's order.
//
// Deciding a voxel needs only a window H around it: a component that reaches the
// window's edge from inside the region of interest spans more than H and stays; any
// other component lies wholly inside the window, so its bounding box is exact. Every
// chunk therefore flips exactly what a global pass would.
//
// Thread safety: pure over caller-owned grids.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "common/octree/voxel_grid.h"

namespace cave {

struct CleanupStats {
  uint64_t components_flipped = 0;  // components flipped inside the window
  uint64_t voxels_flipped = 0;
  // Flipped components whose lexicographically smallest voxel lies in `count_box`:
  // summing this over all chunks counts every component of the world once.
  uint64_t components_counted = 0;
};

// Flips, in the sub-box [window_lo, window_lo + window_size) of *grid, every component
// of voxels equal to `material` (true = stone) that does not touch the sub-box's
// border and whose bounding box is smaller than `extent` on every axis. Voxels outside
// the sub-box are neither read nor written. `count_lo`/`count_size` select the box of
// CleanupStats::components_counted (grid coordinates).
void FlipSmallComponents(VoxelGrid* grid, bool material, int extent, const glm::ivec3& window_lo,
                         const glm::ivec3& window_size, const glm::ivec3& count_lo,
                         const glm::ivec3& count_size, CleanupStats* stats);

}  // namespace cave
