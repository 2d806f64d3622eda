// The air flood fill on the octree (thesis 3.3, Fig. 3.18): starting from an air seed
// inside the cave, visit every air leaf 6-connected to it through the octree's
// neighbour relation (Table 3.2, Fig. 3.16), record the boundary faces between reached
// air and stone on the way, and afterwards turn every unreached air leaf (an air pocket)
// into stone.
//
// Face ownership follows Fig. 3.18: of an air leaf and a stone leaf sharing a face, the
// smaller one owns it (on a tie, the stone leaf). Faces on the root's boundary belong to
// the air leaf, because the outside counts as stone. A node owns whole faces only: when
// the neighbour is larger the whole face of the smaller node touches it.
//
// Slips in Fig. 3.18 that we do not copy: its "up" probe offsets by -length in y (up is
// +y: the children it then descends into, 4-7, are the lower ones of the node above),
// and "POP TEMPQ into TEMPQ" pops into the queue instead of OCTREENEXT.
//
// Thread safety: mutates the tree; no concurrent access to it during the call.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "common/octree/octree.h"

namespace cave {

struct FloodFillStats {
  bool seeded = false;  // false: no air leaf to start from (no cave)
  uint64_t reached_air_nodes = 0;
  uint64_t air_pocket_nodes = 0;  // unreached air leaves turned to stone
  uint64_t air_pocket_voxels_filled = 0;
  uint64_t octree_lookups = 0;  // point locations, cf. Table 3.9
  // Table 3.6's boundary leaf counts. We read "inside" as inside the cave (air leaves
  // owning faces) and "outside" as the rock (stone leaves owning faces). Section 3.1
  // calls stone "inside of cave model", the opposite reading, but Table 3.6 has more
  // outside than inside nodes at every depth, as our stone owners outnumber our air
  // owners (ties go to the stone leaf, Fig. 3.18), so the cave reading is the one that
  // fits the thesis's own figures.
  uint64_t inside_boundary_nodes = 0;
  uint64_t outside_boundary_nodes = 0;
  uint64_t boundary_faces = 0;  // owned faces, each a whole node face
};

// The air leaf nearest to voxel `target` (distance from the voxel centre to the leaf's
// box; ties go to the first leaf in Octree::Leaves() order), or kNoNode if the tree has
// no air. Precondition: the tree is trimmed.
uint32_t NearestAirLeaf(const Octree& tree, const glm::ivec3& target);

// Classification of a voxel outside the tree's root (tree-local voxel coordinates), for
// trees that are one chunk of a larger world; true for stone.
using OutsideClassifier = std::function<bool(const glm::ivec3& voxel)>;

// Runs the fill from the air leaves `seeds` (non-air or non-leaf seeds are skipped;
// seeded is false if none is usable). Sets `reached` and `boundary_dir` on leaves;
// converts pockets. A face on the root's boundary is a boundary face of the air leaf
// if the outside is stone there: always when `outside` is empty (a single model), else
// as `outside` says for the voxel across, in which case air leaves touching the root's
// boundary must be unit voxels (asserted; chunks keep their border finest).
FloodFillStats FloodFillAir(Octree* tree, const std::vector<uint32_t>& seeds,
                            const OutsideClassifier& outside = nullptr);
inline FloodFillStats FloodFillAir(Octree* tree, uint32_t seed) {
  return FloodFillAir(tree, std::vector<uint32_t>{seed});
}

}  // namespace cave
