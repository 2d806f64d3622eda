// 3D simplex noise (Perlin 2001; Gustavson 2005, "Simplex noise demystified"; thesis
// 2.7.1.2 and Figs. 3.28/3.29): the lattice is skewed so each cell splits into six
// tetrahedra, and each of the four corners of the one containing the point adds
// max(0, r^2 - d^2)^4 * (g . d) with g one of Perlin's 12 gradients. Gustavson's
// skew F3 = 1/3, unskew G3 = 1/6, corner ordering and gradient set; the hash is
// our seeded LatticeHash (perm[...] % 12 picks the gradient).
//
// One deliberate change from Gustavson's code: the falloff radius is r^2 = 0.5, not
// 0.6. A point can come as close as squared distance 0.5 (no closer; checked over 2M
// random points) to a lattice vertex that is not a corner of its simplex, so with 0.6 a
// vertex's kernel is still non-zero where the vertex stops contributing: the noise
// jumps across simplex faces, by up to 32 * 0.1^4 = 0.0032. That would break
// Lipschitz(), which octree classification relies on (DESIGN.md, Classify). With 0.5
// every kernel and its gradient vanish on the faces. The output scale is re-derived for
// 0.5 (see kScale below).
//
// Bounds (derived in the .cpp, checked by tests/common/noise/simplex_noise_test.cpp):
//   value:    |n| <= 0.99999 before the clamp to [-1, 1], which is only a safeguard;
//   gradient: |grad n| <= kLipschitz = 7.0.
//
// Thread safety: immutable after construction; Sample() may be called from any number
// of threads at once.
#pragma once

#include <cstdint>

#include "common/noise/lattice_hash.h"

namespace cave {

class SimplexNoise {
 public:
  // Upper bound on |grad Sample| (per unit of the input coordinates), for all seeds.
  static constexpr double kLipschitz = 7.0;

  // Constants of the arithmetic, public so the batch kernel (noise_batch.h) uses the
  // very same values. Skew F3 = (sqrt(3 + 1) - 1) / 3 and unskew G3 = (1 - 1/sqrt(3 + 1))
  // / 3 (Gustavson 2005); the squared falloff radius (0.5, see above).
  static constexpr double kSkew = 1.0 / 3.0;
  static constexpr double kUnskew = 1.0 / 6.0;
  static constexpr double kRadius2 = 0.5;
  // Output scale. For a fixed point n is linear in the corner gradients, so the worst
  // case over all hash tables is sum_c max_g (r^2 - d_c^2)^4 (g . d_c); maximised
  // numerically over the cell (grid, then pattern search from 20000 random starts) it is
  // 0.013007157 (near unskewed offset (0.1669, 0.8331, 0)), so 1 / 76.8809 would reach
  // exactly 1. 76.88 keeps the unclamped maximum at 0.99999. The same analysis for the
  // directional derivative gives max |grad sum| = 0.09062009, i.e. 6.9669 after
  // scaling; kLipschitz = 7.0 rounds that up.
  static constexpr double kScale = 76.88;

  explicit SimplexNoise(uint64_t seed) : hash_(seed) {}

  // Noise at (x, y, z), in [-1, 1]; 0 at every lattice vertex. Periodic with period 256
  // along each axis. Precondition: coordinates finite and of magnitude < 2^60 (so the
  // skewed cell indices and their sum fit in int64; the floor asserts part of it).
  // No allocation; deterministic bit for bit.
  double Sample(double x, double y, double z) const;

  // The permutation (seeded with the constructor's seed), for the batch kernel.
  const LatticeHash& hash() const { return hash_; }

 private:
  LatticeHash hash_;
};

}  // namespace cave
