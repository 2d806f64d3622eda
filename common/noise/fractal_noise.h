// Fractal ("1/f") noise of thesis Fig. 3.30, normalised to [0, 1].
//
// Octave i samples the base noise at P * frequency * 2^i with amplitude 2^-i. The
// thesis's pseudo code forgets to apply the amplitude (it sums PERLINNOISE(P * F)
// unweighted while halving A); we apply it, as its text says ("half amplitudes").
//
// Every octave also shifts its lattice by its own offset in [0, 256)^3 (drawn from
// Prng(HashCombine(seed, kOctaveSalt))), so the octaves' lattice points, where each
// base noise is 0, do not line up at the origin. The value is
//   v = (sum_i 2^-i * base(P * frequency * 2^i + offset_i)) / sum_i 2^-i,
//   Sample = clamp((v + 1) / 2, 0, 1).
// The result is periodic with period 256 / frequency along each axis (the base noises'
// period; every octave's period divides it).
//
// Thread safety: immutable after construction; Sample() may be called from any number
// of threads at once.
#pragma once

#include <array>
#include <cstdint>
#include <variant>

#include <glm/vec3.hpp>

#include "common/noise/noise_kind.h"
#include "common/noise/perlin_noise.h"
#include "common/noise/simplex_noise.h"

namespace cave {

struct NoiseParams {
  NoiseKind kind = NoiseKind::kPerlin;
  uint64_t seed = 1;
  double frequency = 4.0;  // base frequency: periods per unit of the input coordinates
  int octaves = 4;         // 1..16
};

class FractalNoise {
 public:
  static constexpr int kMaxOctaves = 16;

  // Precondition (asserted): 1 <= params.octaves <= 16, frequency finite and > 0.
  explicit FractalNoise(const NoiseParams& params);

  // Value in [0, 1] (exact bounds, clamped). Bit-identical for the same params and
  // point on every x86-64 build of this project. No allocation. Precondition: every
  // octave's coordinates |P * frequency * 2^i| + 256 stay below 2^60 (base noises).
  double Sample(const glm::dvec3& p) const;

  // Bounds used to decide whole octree nodes without sampling (DESIGN.md, Classify):
  // every Sample() lies in [MinValue(), MaxValue()], and
  // |Sample(p) - Sample(q)| <= Lipschitz() * |p - q| for all p, q.
  // Lipschitz() = L_base * frequency * octaves / (2 * sum_i 2^-i): octave i has
  // gradient <= 2^-i * L_base * frequency * 2^i = L_base * frequency, the sum is divided
  // by the amplitude sum and the map to [0, 1] halves it; the clamp cannot increase it.
  // L_base is PerlinNoise::kLipschitz or SimplexNoise::kLipschitz. The bound is for
  // exact arithmetic: computed samples can differ from it by rounding, ~1e-15 absolute.
  double MinValue() const { return 0.0; }
  double MaxValue() const { return 1.0; }
  double Lipschitz() const { return lipschitz_; }

  const NoiseParams& params() const { return params_; }

  // The pieces of Sample() the batch kernel (noise_batch.h) replays: octave i's lattice
  // shift (i in [0, 16), asserted), the amplitude sum Sample() divides by, and the base
  // noise's permutation (valid as long as this object).
  const glm::dvec3& offset(int octave) const;
  double amplitude_sum() const { return amplitude_sum_; }
  const LatticeHash& hash() const;

 private:
  NoiseParams params_;
  std::variant<PerlinNoise, SimplexNoise> base_;
  std::array<glm::dvec3, kMaxOctaves> offsets_;  // lattice shift of octave i
  double amplitude_sum_;
  double lipschitz_;
};

}  // namespace cave
