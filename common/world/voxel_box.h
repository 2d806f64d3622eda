// What the field's two halves (world_field.cpp: voxels; world_field_points.cpp: points)
// share for their bounds: a voxel box in metres and the slack every bound is widened by.
//
// Thread safety: pure.
#pragma once

#include <glm/vec3.hpp>

#include "common/world/world.h"

namespace cave {

// Widening of every bound, far above the rounding error of the expressions involved
// (relative 1e-16 on values of order 1..1e4) and far below any decision that matters.
inline constexpr double kSlack = 1e-9;

// The cube of voxels [lo, lo + size) in metres.
inline Aabb VoxelBoxMetres(const glm::ivec3& lo, const glm::ivec3& size, double voxel_size) {
  return {glm::dvec3(lo) * voxel_size, glm::dvec3(lo + size) * voxel_size};
}

}  // namespace cave
