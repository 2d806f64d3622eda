// Ken Perlin's improved noise (Perlin 2002, "Improving Noise"; thesis 2.7.1.1 and the
// noise of the distribution function, thesis 3.1): gradient noise on the integer
// lattice, 12 edge-midpoint gradients (1,1,0)-style picked by hash & 15, interpolated
// with the quintic fade 6t^5 - 15t^4 + 10t^3. The permutation is seeded (LatticeHash)
// instead of Perlin's fixed table; the arithmetic is his reference code's.
//
// Bounds (derived in the .cpp, also checked by tests/common/noise/perlin_noise_test.cpp):
//   value:    the unclamped function reaches +-1.0364, so Sample() clamps to [-1, 1];
//   gradient: |grad n| <= kLipschitz = 3.75 everywhere (clamping cannot increase it).
//
// Thread safety: immutable after construction; Sample() may be called from any number
// of threads at once.
#pragma once

#include <cstdint>

#include "common/noise/lattice_hash.h"

namespace cave {

class PerlinNoise {
 public:
  // Upper bound on |grad Sample| (per unit of the input coordinates), for all seeds.
  static constexpr double kLipschitz = 3.75;

  explicit PerlinNoise(uint64_t seed) : hash_(seed) {}

  // Noise at (x, y, z), in [-1, 1]; 0 at every integer lattice point. Periodic with
  // period 256 along each axis. Precondition (asserted): coordinates finite and of
  // magnitude < 2^62. No allocation; deterministic bit for bit.
  double Sample(double x, double y, double z) const;

  // The permutation (seeded with the constructor's seed), for the batch kernel.
  const LatticeHash& hash() const { return hash_; }

 private:
  LatticeHash hash_;
};

}  // namespace cave
