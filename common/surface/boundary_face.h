// Boundary faces of the octree (thesis 3.3, Tables 3.3-3.5): the whole node faces that
// the air flood fill assigned to leaves through `boundary_dir`.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include "common/octree/octree.h"

namespace cave {

// An axis-aligned square face in lattice units: the plane axis = `plane` (axis 0 = x,
// 1 = y, 2 = z), covering [u0, u0 + size] x [v0, v0 + size] in the other two axes
// u = axis+1, v = axis+2 (mod 3). Its front (the normal) faces the air: toward +axis if
// `normal_positive`.
struct BoundaryFace {
  int32_t plane = 0;
  int32_t u0 = 0, v0 = 0;
  int32_t size = 1;
  uint8_t axis = 0;
  bool normal_positive = true;

  auto operator<=>(const BoundaryFace&) const = default;
};

// Every face owned by a leaf of `tree`, translated by `origin` (the lattice position of
// the tree's voxel (0, 0, 0)), in sorted (canonical) order. A stone owner's face points
// out of the node; an air owner's face points into it (front faces toward the air, the
// two halves of Table 3.5).
std::vector<BoundaryFace> CollectBoundaryFaces(const Octree& tree, const glm::ivec3& origin);

// Total area (in unit voxel faces) of a face list.
uint64_t TotalArea(const std::vector<BoundaryFace>& faces);

}  // namespace cave
