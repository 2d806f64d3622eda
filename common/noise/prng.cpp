#include "common/noise/prng.h"

#include <cassert>

namespace cave {
namespace {

// 2^64 / golden ratio, the SplitMix64 increment.
constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// SplitMix64's output function (Stafford's "Mix13" variant): a bijection of 64-bit
// values with full avalanche.
uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint64_t RotateLeft(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

}  // namespace

Prng::Prng(uint64_t seed) {
  // SplitMix64: state advances by the gamma, each output is Mix64 of the state.
  for (uint64_t& word : s_) {
    seed += kGoldenGamma;
    word = Mix64(seed);
  }
  // xoshiro's only forbidden state is all zeros; four consecutive SplitMix64 outputs
  // are never all zero (Mix64 is a bijection and only Mix64(0) == 0).
  assert((s_[0] | s_[1] | s_[2] | s_[3]) != 0);
}

uint64_t Prng::Next() {
  const uint64_t result = RotateLeft(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = RotateLeft(s_[3], 45);
  return result;
}

uint64_t Prng::Below(uint64_t n) {
  assert(n > 0);
  // The high word of x * n is uniform in [0, n) unless the low word falls in the
  // first (2^64 mod n) values of an interval; those draws are rejected.
  unsigned __int128 m = static_cast<unsigned __int128>(Next()) * n;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    while (low < threshold) {
      m = static_cast<unsigned __int128>(Next()) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

double Prng::Uniform01() {
  return static_cast<double>(Next() >> 11) * 0x1.0p-53;
}

uint64_t HashCombine(uint64_t a, uint64_t b) {
  return Mix64(Mix64(a + kGoldenGamma) ^ b);
}

}  // namespace cave
