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

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/world/world_field.h"

namespace cave {

// 6 halvings: within 1/128 voxel of the crossing (4 mm at 0.5 m voxels, 3 cm at 4 m),
// well below what the eye or the 1/1024-voxel fixed point of a coarse chunk cares about
// beside the smoothing's own error (tenths of a voxel); 8 field evaluations per vertex.
inline constexpr int kSurfaceProjectionSteps = 6;

// The point of the segment q - 0.5 n .. q + 0.5 n (lattice units of `field`'s level)
// where `field` changes material, by `steps` bisection steps, or q itself if both ends
// have the same material (also for n = 0). `cache`: the caller's point cache for
// IsStoneAtLattice (one per thread; it does not change the result). Precondition:
// steps >= 0.
glm::dvec3 ProjectOntoSurface(const WorldField& field, const glm::dvec3& q, const glm::dvec3& n,
                              int steps, WorldField::PointCache* cache);

}  // namespace cave
