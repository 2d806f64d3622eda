// Helpers shared by the noise tests: fixed golden sample points, random points and
// directions from our own Prng, and an empirical Lipschitz check.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "common/noise/prng.h"

namespace cave::testing {

// Points for the bit-exact golden values: inside one cell, negative, far from the
// origin (1e6..3e6), across the 256-period wrap, and next to the origin.
inline constexpr std::array<glm::dvec3, 8> kGoldenPoints = {{
    {0.5, 0.25, 0.125},
    {1.75, -2.5, 3.125},
    {-0.3, -0.7, -1.9},
    {12.34, 56.78, 90.12},
    {-123.456, 789.012, -345.678},
    {1e6 + 0.3, -2e6 + 0.7, 3e6 + 0.11},
    {255.9, 256.1, -256.5},
    {0.001, 0.002, 0.003},
}};

// Uniform in [-extent, extent)^3.
inline glm::dvec3 RandomPoint(Prng& rng, double extent) {
  const double x = (rng.Uniform01() * 2 - 1) * extent;
  const double y = (rng.Uniform01() * 2 - 1) * extent;
  const double z = (rng.Uniform01() * 2 - 1) * extent;
  return {x, y, z};
}

// Uniform on the unit sphere (Archimedes: z uniform, azimuth uniform).
inline glm::dvec3 RandomUnitVector(Prng& rng) {
  const double z = rng.Uniform01() * 2 - 1;
  const double phi = rng.Uniform01() * 6.283185307179586;
  const double r = std::sqrt(1 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

struct LipschitzStats {
  double max_ratio = 0;  // max over pairs of |f(p) - f(q)| / (bound * |p - q|)
  int violations = 0;    // pairs with |f(p) - f(q)| > bound * |p - q| + kRoundingSlack
};

// Rounding in the two samples is ~1e-16 absolute; the bound is for exact arithmetic.
inline constexpr double kRoundingSlack = 1e-13;

// Samples `pairs` pairs p, q = p + eps * dir with p uniform in [-extent, extent)^3, dir
// a random unit vector and eps log-uniform in [1e-6, 1e-1] (units of the input).
template <typename F>
LipschitzStats MeasureLipschitz(const F& f, double bound, uint64_t seed, int pairs, double extent) {
  Prng rng(seed);
  LipschitzStats stats;
  for (int i = 0; i < pairs; ++i) {
    const glm::dvec3 p = RandomPoint(rng, extent);
    const glm::dvec3 dir = RandomUnitVector(rng);
    const double eps = std::pow(10.0, -6.0 + 5.0 * rng.Uniform01());
    const glm::dvec3 q = p + eps * dir;
    const double distance = glm::length(q - p);
    const double change = std::abs(f(p) - f(q));
    stats.max_ratio = std::max(stats.max_ratio, change / (bound * distance));
    if (change > bound * distance + kRoundingSlack) ++stats.violations;
  }
  return stats;
}

}  // namespace cave::testing
