// Bottom-up construction of the voxel octree (thesis 3.2): a scan-line fill from the
// stone seed decides which voxels are sampled and inserted (Figs. 3.7-3.9), inserts
// merge full sibling sets on the way (Fig. 3.10), and a final trim turns the remaining
// null nodes into air (Fig. 3.11). Stone that the fill cannot reach from the seed is
// never inserted: that is how floating rock disappears.
//
// Departures from the thesis, and why:
// - The stone seed is the outside of the model, which counts as stone (so the final
//   surface is closed): every stone voxel on the grid's border is 6-adjacent to it and
//   seeds the fill. The thesis takes one stone point; for its sphere model the whole
//   outside is one component, so the result is the same and no seed has to be guessed.
// - Each voxel's material is sampled at most once (a bit per voxel remembers it). The
//   thesis re-samples air voxels each time the fill meets them ("there are still many
//   duplicate calculations ... even when the scan line flood fill algorithm was
//   used", 3.4.2), so our sample counts are at or below Table 3.8's approach 3.
//
// Thread safety: pure; `is_stone` is called from the calling thread only.
#pragma once

#include <cstdint>
#include <functional>

#include "common/octree/octree.h"
#include "common/octree/voxel_grid.h"

namespace cave {

// The raw classification of voxel (x, y, z); true for stone.
using VoxelClassifier = std::function<bool(int x, int y, int z)>;

struct OctreeBuildStats {
  uint64_t samples = 0;                       // calls of the classifier by the fill
  uint64_t stone_voxels_inserted = 0;         // stone reached from the seed
  uint64_t floating_rock_voxels_removed = 0;  // stone not reached (if counted)
  uint64_t diagnostic_samples = 0;            // extra calls made only to count the above
};

// Builds and trims the octree of thesis depth `depth`. With count_floating_rock the
// voxels the fill never sampled are classified afterwards (counted apart from
// `samples`) to report how much floating rock the fill dropped.
Octree BuildOctree(int depth, const VoxelClassifier& is_stone, bool count_floating_rock,
                   OctreeBuildStats* stats);

// The octree's classification as a dense grid (stone leaves set), for checks and for
// the surface stage.
VoxelGrid Rasterize(const Octree& tree);

}  // namespace cave
