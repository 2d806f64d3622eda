// Our own fixed pseudo-random number generator, so generation never depends on the
// standard library's engines or distributions (DESIGN.md, Determinism): the same seed
// gives the same sequence on every build and every platform.
//
// Engine: xoshiro256** (Blackman & Vigna, 2018), 256-bit state, period 2^256 - 1. The
// state is expanded from the 64-bit seed with SplitMix64 (Steele, Lea & Flood, 2014),
// as the xoshiro authors recommend, so nearby seeds (1, 2, 3, ...) still give
// unrelated sequences.
//
// Thread safety: a Prng is a mutable value; use one per thread (derive its seed with
// HashCombine). HashCombine is a pure function and may be called from anywhere.
#pragma once

#include <array>
#include <cstdint>

namespace cave {

class Prng {
 public:
  explicit Prng(uint64_t seed);

  // The next 64 uniformly distributed bits.
  uint64_t Next();

  // Uniform integer in [0, n), without modulo bias (Lemire 2019, "Fast random integer
  // generation in an interval": multiply-high with rejection of the short interval).
  // Precondition (asserted): n > 0.
  uint64_t Below(uint64_t n);

  // Uniform double in [0, 1): the top 53 bits of Next() times 2^-53, so every value
  // is a multiple of 2^-53 and 1.0 is never returned.
  double Uniform01();

 private:
  std::array<uint64_t, 4> s_;
};

// Deterministic, well-mixed combination of two 64-bit values, for deriving sub-seeds
// (e.g. HashCombine(world_seed, chamber_index), HashCombine(seed, kOctaveSalt)).
// Not symmetric: HashCombine(a, b) != HashCombine(b, a) in general. For a fixed `a` it
// is a bijection of `b` (and vice versa), so distinct salts never collide.
// Built from the SplitMix64 finaliser: Mix(Mix(a + golden_gamma) ^ b).
uint64_t HashCombine(uint64_t a, uint64_t b);

}  // namespace cave
