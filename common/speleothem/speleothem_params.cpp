#include "common/speleothem/speleothem_params.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "common/speleothem/stalactite_profile.h"

namespace cave {
namespace {

bool InRange(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

// One family of the defaults: radii as fractions of the cave's width, the length/radius
// ratio of its largest stalactite, and the expected fraction of the footprint its discs
// cover (overlaps counted twice).
struct FamilyShape {
  double min_fraction, max_fraction, aspect, coverage;
};

// Fig. 5.6's families on a 500-wide map (see the header). Coverages chosen by eye on
// renders of the default sphere cave (bias 0.05) at N = 64, 128 and 256: the roof shows
// a few dozen to ~150 formations with bare rock between them, and only a few pairs near
// the walls, where the cave is low, merge into columns.
constexpr FamilyShape kDefaultFamilies[] = {
    {0.04, 0.10, 1.2, 0.12},  // stocky: r 20-50, scale 0.5
    {0.02, 0.04, 1.6, 0.12},  // medium: r 10-20, scale 1
    {0.01, 0.02, 5.0, 0.08},  // slender: r 5-10, scale 10 (length/radius 11 there)
};

}  // namespace

Status CheckSpeleothemParams(const SpeleothemParams& p) {
  if (p.families.size() > static_cast<size_t>(kMaxSpeleothemFamilies)) {
    return Unexpected("at most " + std::to_string(kMaxSpeleothemFamilies) + " stalactite families");
  }
  for (size_t i = 0; i < p.families.size(); ++i) {
    const SpeleothemFamily& f = p.families[i];
    const std::string name = "stalactite family " + std::to_string(i) + ": ";
    if (f.count < 0 || f.count > kMaxStalactitesPerFamily) {
      return Unexpected(name + "count must be between 0 and " +
                        std::to_string(kMaxStalactitesPerFamily));
    }
    if (!InRange(f.min_radius, kMinStalactiteRadius, kMaxStalactiteRadius) ||
        !InRange(f.max_radius, f.min_radius, kMaxStalactiteRadius)) {
      return Unexpected(name + "radii must satisfy 1.5 <= min_radius <= max_radius <= 1e4");
    }
    if (!InRange(f.scale, 0.0, kMaxStalactiteScale) || f.scale == 0.0) {
      return Unexpected(name + "scale must be a finite number in (0, 1000]");
    }
  }
  if (!InRange(p.ratio, 1.0, kMaxStalagmiteRatio) || p.ratio == 1.0) {
    return Unexpected("stalagmite ratio must be a finite number in (1, 10]");
  }
  return OkStatus();
}

SpeleothemParams DefaultSpeleothemParams(double horizontal_size, uint64_t seed) {
  assert(horizontal_size >= 1.0 && horizontal_size <= 1e5);
  SpeleothemParams params;
  params.seed = seed;
  const double area = horizontal_size * horizontal_size;
  for (const FamilyShape& shape : kDefaultFamilies) {
    SpeleothemFamily f;
    f.min_radius = std::max(kMinStalactiteRadius, shape.min_fraction * horizontal_size);
    f.max_radius =
        std::min(kMaxStalactiteRadius, f.min_radius * (shape.max_fraction / shape.min_fraction));
    f.scale = shape.aspect * f.max_radius / StalactiteHeight(f.max_radius, 1.0);
    // E[pi r^2] for r uniform in [a, b] is pi (a^2 + ab + b^2) / 3.
    const double a = f.min_radius, b = f.max_radius;
    const double disc = std::numbers::pi * (a * a + a * b + b * b) / 3.0;
    f.count = static_cast<int>(
        std::min<double>(kMaxStalactitesPerFamily, std::round(shape.coverage * area / disc)));
    params.families.push_back(f);
  }
  assert(CheckSpeleothemParams(params));
  return params;
}

}  // namespace cave
