// The seeded integer-lattice hash shared by Perlin and simplex noise (thesis 2.7.1:
// "use a hash function to choose a gradient from the lookup table according to the
// coordinates"), plus the exact floor both noises use to find their lattice cell.
//
// The hash is Perlin's permutation table: the numbers 0..255 shuffled by Fisher-Yates
// with our Prng seeded from the noise seed, stored twice (512 entries) so that nested
// lookups perm[perm[perm[x] + y] + z] with x, y, z in [0, 255] never need a wrap.
// Consequence: both noises are periodic with period 256 lattice units along each axis.
//
// Thread safety: immutable after construction; read from any number of threads.
// kEdgeGradients is a constant.
#pragma once

#include <array>
#include <cassert>
#include <cstdint>

namespace cave {

// The gradients both noises pick with the hash: entries 0..11 are the midpoints of the
// 12 cube edges (Gustavson's grad3, simplex noise takes hash % 12); entries 12..15
// repeat four of them (Perlin 2002's table, so Perlin noise can take hash & 15 without a
// modulo). Every component is -1, 0 or +1, so g.x * x + g.y * y + g.z * z is exact up to
// the final additions. Shared with the batch kernel (noise_batch.h), which must pick the
// same gradient bit for bit.
struct LatticeGradient {
  double x, y, z;
};
inline constexpr LatticeGradient kEdgeGradients[16] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {0, -1, 1}, {-1, 1, 0}, {0, -1, -1}};

class LatticeHash {
 public:
  static constexpr int kSize = 256;

  explicit LatticeHash(uint64_t seed);

  // perm[i] for i in [0, 512); perm[i + 256] == perm[i].
  int operator[](int i) const { return perm_[static_cast<unsigned>(i)]; }

 private:
  std::array<uint8_t, 2 * kSize> perm_;
};

// floor(v) as an integer, bit-identical to std::floor but branch-free and without a
// libm call (baseline x86-64 has no SSE4.1 roundsd). Precondition (asserted): v is
// finite and |v| < 2^62, so the conversion is defined.
inline int64_t FloorToInt64(double v) {
  assert(v > -0x1p62 && v < 0x1p62);
  const int64_t truncated = static_cast<int64_t>(v);
  return truncated - static_cast<int64_t>(v < static_cast<double>(truncated));
}

}  // namespace cave
