// The distribution function's t over many points for one primitive, with SIMD, bit for
// bit the scalar expressions (thesis 3.1: t = min over primitives of the remapped
// normalised distance).
//
// Why: with the noise and the bias test in SIMD kernels (noise_batch.h, bias_batch.h),
// the shapes' distances, each a square root and two divisions evaluated point by point,
// were the largest cost left in the surface projection's batches (9 % of a dense chunk,
// perf). Every lane performs ShapeDistance's IEEE operations (shape_distance.h) in its
// order, glm's dot as (x x + y y) + z z, std::max, std::min and std::clamp as their
// comparisons (never Min/Max instructions, which treat zeros of either sign and NaN
// differently), with no fused multiply-add (the build has -ffp-contract=off), so each
// lane's result is the scalar one.
//
// Targets: Highway's dynamic dispatch, the process-wide choice of noise_batch.h (also
// governed by CAVE_NOISE_SCALAR and ForceNoiseBatchTargetForTest); the same bits on
// every target (tested on each).
//
// Thread safety: pure over caller-owned arrays.
#pragma once

#include <algorithm>
#include <cstddef>

#include <glm/vec3.hpp>

#include "common/distribution/shape.h"

namespace cave {

// max(0, d - core) / (1 - core): a primitive's normalised distance d remapped so that its
// core (d <= core) is 0 (thesis 3.1's t before the minimum over primitives).
inline double RemapDistance(double d, double core) {
  return std::max(0.0, d - core) / (1.0 - core);
}

// Points in structure-of-arrays form, in metres, each with the cube of its voxel (lo_*
// and hi_* corners), which the primitive's bounds must meet for it to count.
struct ShapePoints {
  const double* x;
  const double* y;
  const double* z;
  const double* lo_x;
  const double* lo_y;
  const double* lo_z;
  const double* hi_x;
  const double* hi_y;
  const double* hi_z;
};

// For every k in [0, n) where bound < t[k] and the box [box_lo, box_hi] meets point k's
// cube (closed intervals, as Aabb::Intersects):
//   t[k] = std::min(t[k], RemapDistance(ShapeDistance(shape, p_k), core)),
// other t[k] unchanged, bit for bit the scalar expressions. A caller that wants every
// point passes bound = -infinity and an infinite box. No alignment required; t must not
// overlap the points. No allocation.
void LowerToShape(const Shape& shape, double core, double bound, const glm::dvec3& box_lo,
                  const glm::dvec3& box_hi, const ShapePoints& points, size_t n, double* t);

}  // namespace cave
