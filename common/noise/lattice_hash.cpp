#include "common/noise/lattice_hash.h"

#include <utility>

#include "common/noise/prng.h"

namespace cave {

LatticeHash::LatticeHash(uint64_t seed) {
  for (int i = 0; i < kSize; ++i) perm_[i] = static_cast<uint8_t>(i);
  // Fisher-Yates (Durstenfeld): swap each slot with a uniformly chosen one at or below it.
  Prng rng(seed);
  for (int i = kSize - 1; i > 0; --i) {
    const auto j = static_cast<int>(rng.Below(static_cast<uint64_t>(i) + 1));
    std::swap(perm_[i], perm_[j]);
  }
  for (int i = 0; i < kSize; ++i) perm_[kSize + i] = perm_[i];
}

}  // namespace cave
