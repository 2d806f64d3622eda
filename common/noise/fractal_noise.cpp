#include "common/noise/fractal_noise.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "common/noise/prng.h"

namespace cave {
namespace {

// Salt for the octave-offset stream, so it is independent of the permutation stream,
// which is seeded with the seed itself (arbitrary constant: "octaves" in ASCII).
constexpr uint64_t kOctaveSalt = 0x6F63746176657300ull;

std::variant<PerlinNoise, SimplexNoise> MakeBase(const NoiseParams& params) {
  if (params.kind == NoiseKind::kSimplex) {
    return std::variant<PerlinNoise, SimplexNoise>(std::in_place_type<SimplexNoise>, params.seed);
  }
  return std::variant<PerlinNoise, SimplexNoise>(std::in_place_type<PerlinNoise>, params.seed);
}

template <typename Base>
double OctaveSum(const Base& base, const glm::dvec3& p, double frequency, int octaves,
                 const std::array<glm::dvec3, FractalNoise::kMaxOctaves>& offsets) {
  double sum = 0.0;
  double amplitude = 1.0;
  for (int i = 0; i < octaves; ++i) {
    const glm::dvec3 q = p * frequency + offsets[i];
    sum += amplitude * base.Sample(q.x, q.y, q.z);
    frequency *= 2.0;  // exact: powers of two
    amplitude *= 0.5;
  }
  return sum;
}

}  // namespace

FractalNoise::FractalNoise(const NoiseParams& params)
    : params_(params), base_(MakeBase(params)), offsets_{}, amplitude_sum_(0.0) {
  assert(params.octaves >= 1 && params.octaves <= kMaxOctaves);
  assert(std::isfinite(params.frequency) && params.frequency > 0.0);
  Prng rng(HashCombine(params.seed, kOctaveSalt));
  for (glm::dvec3& offset : offsets_) {
    // Uniform01() * 256 is exact; all 16 are drawn whatever `octaves` is, so octave i
    // has the same offset for every octave count.
    offset.x = rng.Uniform01() * LatticeHash::kSize;
    offset.y = rng.Uniform01() * LatticeHash::kSize;
    offset.z = rng.Uniform01() * LatticeHash::kSize;
  }
  double amplitude = 1.0;
  for (int i = 0; i < params.octaves; ++i) {
    amplitude_sum_ += amplitude;
    amplitude *= 0.5;
  }
  const double base_lipschitz =
      params.kind == NoiseKind::kSimplex ? SimplexNoise::kLipschitz : PerlinNoise::kLipschitz;
  lipschitz_ = base_lipschitz * params.frequency * params.octaves / (2.0 * amplitude_sum_);
}

double FractalNoise::Sample(const glm::dvec3& p) const {
  const double sum = std::visit(
      [&](const auto& base) {
        return OctaveSum(base, p, params_.frequency, params_.octaves, offsets_);
      },
      base_);
  return std::clamp((sum / amplitude_sum_ + 1.0) * 0.5, 0.0, 1.0);
}

const glm::dvec3& FractalNoise::offset(int octave) const {
  assert(octave >= 0 && octave < kMaxOctaves);
  return offsets_[static_cast<size_t>(octave)];
}

const LatticeHash& FractalNoise::hash() const {
  return std::visit([](const auto& base) -> const LatticeHash& { return base.hash(); }, base_);
}

}  // namespace cave
