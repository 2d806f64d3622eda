// The shape of one stalactite (thesis 5.1, eq. 5.1 and Fig. 5.1, after Short et al.
// 2005): the length of a stalactite as a function of its radius,
//
//   l(r) = scale * (0.75 r^(4/3) - r^(2/3) - (1/3) ln r),
//
// read as a profile: at horizontal distance d from the centre of a stalactite of radius
// R it hangs h(d) = l(R) - l(d) below the ceiling. The thesis's GET_LENGTH (Fig. 5.1)
// omits `scale`, which its text says controls slenderness; we apply it.
//
// l'(r) = scale * (r^(1/3) - (2/3) r^(-1/3) - 1 / (3r)) vanishes at r = 1 only and l is
// convex there, so l falls on (0, 1], has its minimum l(1) = -scale / 4 and rises on
// [1, inf). h is therefore monotonic only for d >= 1; inside d < 1 (the tip) we hold it
// at h(1) = l(R) - l(1). The thesis adds l(R) at d == 0 only and evaluates l(d) for every
// other d, which is finite but makes the tip a dimple (h rises again as d falls below 1)
// and would be infinite at d == 0, where l(0) = +infinity (the -ln r term).
//
// All functions are pure (libm pow and log: bit-exact for a given build) and thread-safe.
#pragma once

namespace cave {

// l(r) of eq. 5.1. Precondition (asserted): r > 0, scale > 0.
double StalactiteLength(double r, double scale);

// The full length of a stalactite of radius `radius`: h(0) = l(radius) - l(1) > 0.
// Precondition (asserted): radius > 1, scale > 0.
double StalactiteHeight(double radius, double scale);

// h(d): how far the stalactite hangs below the ceiling at horizontal distance d from its
// centre: l(radius) - l(max(d, 1)) for d <= radius, 0 beyond. h(radius) == 0 and h is
// continuous and non-increasing in d. Precondition (asserted): radius > 1, scale > 0,
// d >= 0.
double StalactiteProfile(double radius, double scale, double d);

}  // namespace cave
