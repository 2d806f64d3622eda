// Projection of smoothed vertices onto the surface of the distribution function.
//
// Laplacian smoothing (thesis eq. 4.1) of a voxel staircase keeps the staircase's
// shape, badly so at coarse levels and on steep formations. After smoothing, each
// vertex of a chunk's extended mesh moves to where the field itself changes material
// along the vertex's smoothed normal: on the segment q - r n .. q + r n (q the vertex in
// its lattice's units, n its unit normal into the air, r half a voxel of that lattice),
// found by bisection on WorldField::IsStoneAtLattice, with a fixed number of steps.
// Where both ends have the same material (no crossing within half a voxel, or no
// usable normal) the vertex stays.
//
// Seams: every step is a pure function of the bits of (q, n) and the field. A vertex
// that two chunks share has the same smoothed position and normal in both (DESIGN.md,
// Seams between chunks), so both move it to the same bits. Across a level border the
// finer chunk holds the coarser chunk's vertices scaled by 2 (coarse_band.h); it
// projects them in the coarser lattice (q = p / 2, exact) with the coarser level's
// field and r = half a coarse voxel, exactly the coarser chunk's computation, and scales
// back (exact): the same bits again.
//
// Steps: after kSurfaceProjectionSteps halvings the crossing is known to within
// 2^-steps voxel; the vertex takes the midpoint of the last interval, at most
// 2^-(steps + 1) voxel from the crossing the bisection follows.
//
// Thread safety: pure over caller-owned data (the field is thread-safe).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/world/world_field.h"

namespace cave {

// 6 halvings: within 1/128 voxel of the crossing (4 mm at 0.5 m voxels, 3 cm at 4 m),
// well below what the eye or the 1/1024-voxel fixed point of a coarse chunk cares about
// beside the smoothing's own error (tenths of a voxel); 8 field evaluations per vertex.
inline constexpr int kSurfaceProjectionSteps = 6;

// Caller-kept buffers of ProjectOntoSurface (one per thread, reused from call to call,
// with any field: the field's point scratch keeps candidate primitives per cell for the
// field that filled it, WorldField::PointScratch).
struct ProjectionScratch {
  WorldField::PointScratch field;
  std::vector<glm::dvec3> points;
  std::vector<uint8_t> stone, lo_stone;
  std::vector<double> lo, hi;
  std::vector<uint32_t> active;
};

// For each i in [0, count): out[i] = the point of the segment q[i] - 0.5 n[i] ..
// q[i] + 0.5 n[i] (lattice units of `field`'s level) where `field` changes material, by
// `steps` bisection steps, or q[i] itself if both ends have the same material (also for
// n[i] = 0). The bisection runs for all segments at once, one round of field
// evaluations per step (WorldField's batch IsStoneAtLattice: SIMD noise), with each
// segment's points and arithmetic those of a bisection run alone, so the result is a
// pure function of (q[i], n[i]) bit for bit, whatever else is in the batch (tested
// against a one-point bisection). out must not overlap q or n. Precondition: steps >= 0.
void ProjectOntoSurface(const WorldField& field, const glm::dvec3* q, const glm::dvec3* n,
                        size_t count, int steps, glm::dvec3* out, ProjectionScratch* scratch);

}  // namespace cave
