#include "common/speleothem/speleothem_field.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>

#include "common/noise/prng.h"
#include "common/speleothem/stalactite_profile.h"

namespace cave {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Smallest trace step, and the bisection tolerance of the anchors (voxels). An anchor
// only needs to lie at or beyond the t = 1 crossing, which the outer end of the bracket
// guarantees, so a coarse tolerance suffices.
constexpr double kMinStep = 1.0 / 16.0;
constexpr double kAnchorTolerance = 1.0 / 16.0;

// The foundation's t along the vertical line through (x, z).
struct ColumnLine {
  const Foundation& foundation;
  double lipschitz;  // of t (max over shapes: t is their minimum)
  double x, z;

  double T(double y) const { return foundation.NormalisedDistance(glm::dvec3(x, y, z)); }

  // The first crossing into t <= level met going from `from` to `to`, where T(from) >
  // level (asserted), or nullopt if there is none. Steps of (t - level) / lipschitz
  // cannot jump over the crossing (t falls by at most lipschitz per unit); the final
  // bracket [outside, inside] is bisected down to `tolerance`. Returns the bracket's
  // outer end (T > level there) if `outer`, else its midpoint.
  std::optional<double> FirstCrossing(double from, double to, double level, double tolerance,
                                      bool outer) const {
    double y_out = from;
    double t = T(from);
    assert(t > level);
    double y_in;
    for (;;) {
      if (y_out == to) return std::nullopt;
      const double step = std::max((t - level) / lipschitz, kMinStep);
      const double y = to > from ? std::min(y_out + step, to) : std::max(y_out - step, to);
      const double t_y = T(y);
      if (t_y <= level) {
        y_in = y;
        break;
      }
      y_out = y;
      t = t_y;
    }
    while (std::abs(y_in - y_out) > tolerance) {
      const double mid = 0.5 * (y_in + y_out);
      (T(mid) <= level ? y_in : y_out) = mid;
    }
    return outer ? y_out : 0.5 * (y_in + y_out);
  }

  // The wall crossing (t == wall_level) and its anchor (t reaches 1 beyond it) met first
  // going from `from` to `to`; both NaN if the line starts inside t <= wall_level or
  // never reaches it.
  void Trace(double from, double to, double wall_level, double* wall, double* anchor) const {
    *wall = *anchor = kNaN;
    const double t_from = T(from);
    if (t_from <= wall_level) return;
    double start = from;
    if (t_from > 1.0) {
      const std::optional<double> a = FirstCrossing(from, to, 1.0, kAnchorTolerance, true);
      if (!a) return;
      start = *a;
    }
    const std::optional<double> w =
        FirstCrossing(start, to, wall_level, SpeleothemField::kWallTolerance, false);
    if (!w) return;
    *wall = *w;
    *anchor = start;
  }
};

}  // namespace

double WallLevel(double bias) {
  assert(bias > 0.0 && bias < 1.0);
  return std::pow(0.5, std::log(0.5) / std::log(bias));
}

SpeleothemField::SpeleothemField(const SpeleothemParams& params, const Foundation& foundation,
                                 double wall_level, glm::ivec2 footprint_lo,
                                 glm::ivec2 footprint_hi, int y_lo, int y_hi)
    : lo_(footprint_lo), hi_(footprint_hi), ratio_(params.ratio), wall_level_(wall_level) {
  assert(CheckSpeleothemParams(params));
  assert(lo_.x < hi_.x && lo_.y < hi_.y && y_lo < y_hi);
  const int64_t width = int64_t{hi_.x} - lo_.x, depth = int64_t{hi_.y} - lo_.y;
  assert(width <= (int64_t{1} << 24) && depth <= (int64_t{1} << 24) &&
         width * depth <= (int64_t{1} << 24));
  const size_t cells = static_cast<size_t>(width * depth);
  height_.assign(cells, 0.0);
  columns_.assign(cells, Column{kNaN, kNaN, kNaN, kNaN});

  // 5.1: place every family's stalactites, then add their profiles to the map.
  for (size_t i = 0; i < params.families.size(); ++i) {
    const SpeleothemFamily& f = params.families[i];
    Prng rng(HashCombine(params.seed, i));
    for (int k = 0; k < f.count; ++k) {
      Stalactite s;
      s.centre.x = lo_.x + rng.Uniform01() * static_cast<double>(width);
      s.centre.y = lo_.y + rng.Uniform01() * static_cast<double>(depth);
      s.radius = f.min_radius + rng.Uniform01() * (f.max_radius - f.min_radius);
      s.scale = f.scale;
      stalactites_.push_back(s);
    }
  }
  for (const Stalactite& s : stalactites_) AddStalactite(s);
  const size_t w1 = static_cast<size_t>(width) + 1;
  formation_sum_.assign(w1 * (static_cast<size_t>(depth) + 1), 0);
  for (int64_t z = 0; z < depth; ++z) {
    for (int64_t x = 0; x < width; ++x) {
      const uint32_t here = height_[static_cast<size_t>(x + z * width)] > 0.0 ? 1u : 0u;
      formation_sum_[(z + 1) * w1 + (x + 1)] = here + formation_sum_[z * w1 + (x + 1)] +
                                               formation_sum_[(z + 1) * w1 + x] -
                                               formation_sum_[z * w1 + x];
    }
  }

  // Per-column ceiling and floor, only where a formation needs them.
  if (foundation.shapes.empty()) return;  // t = +infinity: all stone, no cave
  double lipschitz = 0.0;
  for (const Shape& shape : foundation.shapes) {
    lipschitz = std::max(lipschitz, NormalisedDistanceLipschitz(shape));
  }
  for (int z = lo_.y; z < hi_.y; ++z) {
    for (int x = lo_.x; x < hi_.x; ++x) {
      const size_t i = Index(x, z);
      if (height_[i] <= 0.0) continue;
      const ColumnLine line{foundation, lipschitz, x + 0.5, z + 0.5};
      Column& c = columns_[i];
      line.Trace(y_hi, y_lo, wall_level_, &c.ceiling, &c.ceiling_anchor);
      line.Trace(y_lo, y_hi, wall_level_, &c.floor, &c.floor_anchor);
    }
  }
}

void SpeleothemField::AddStalactite(const Stalactite& s) {
  // Cells whose centre can lie within the radius: floor(c - r - 0.5) .. ceil(c + r - 0.5),
  // clipped to the footprint.
  const auto first = [](double c, double r, int lo) {
    return static_cast<int>(std::max<double>(lo, std::floor(c - r - 0.5)));
  };
  const auto last = [](double c, double r, int hi) {
    return static_cast<int>(std::min<double>(hi - 1, std::ceil(c + r - 0.5)));
  };
  const int x0 = first(s.centre.x, s.radius, lo_.x), x1 = last(s.centre.x, s.radius, hi_.x);
  const int z0 = first(s.centre.y, s.radius, lo_.y), z1 = last(s.centre.y, s.radius, hi_.y);
  for (int z = z0; z <= z1; ++z) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - s.centre.x, dz = z + 0.5 - s.centre.y;
      const double d = std::sqrt(dx * dx + dz * dz);
      if (d < s.radius) height_[Index(x, z)] += StalactiteProfile(s.radius, s.scale, d);
    }
  }
}

bool SpeleothemField::IsStone(const glm::dvec3& p) const {
  const double fx = std::floor(p.x), fz = std::floor(p.z);
  // Written so that NaN coordinates fail the test.
  if (!(fx >= lo_.x && fx < hi_.x && fz >= lo_.y && fz < hi_.y) || !std::isfinite(p.y)) {
    return false;
  }
  const size_t i = Index(static_cast<int>(fx), static_cast<int>(fz));
  const double h = height_[i];
  if (h <= 0.0) return false;
  const Column& c = columns_[i];
  const bool has_ceiling = !std::isnan(c.ceiling), has_floor = !std::isnan(c.floor);
  if (has_ceiling && has_floor && c.ceiling - h <= c.floor + ratio_ * h) {
    return p.y >= c.floor_anchor && p.y <= c.ceiling_anchor;  // a column
  }
  if (has_ceiling && p.y > c.ceiling - h && p.y <= c.ceiling_anchor) return true;
  return has_floor && p.y >= c.floor_anchor && p.y < c.floor + ratio_ * h;
}

size_t SpeleothemField::Index(int x, int z) const {
  assert(x >= lo_.x && x < hi_.x && z >= lo_.y && z < hi_.y);
  return static_cast<size_t>((int64_t{z} - lo_.y) * (int64_t{hi_.x} - lo_.x) +
                             (int64_t{x} - lo_.x));
}

double SpeleothemField::Height(int x, int z) const {
  return height_[Index(x, z)];
}
double SpeleothemField::Ceiling(int x, int z) const {
  return columns_[Index(x, z)].ceiling;
}
double SpeleothemField::Floor(int x, int z) const {
  return columns_[Index(x, z)].floor;
}
double SpeleothemField::CeilingAnchor(int x, int z) const {
  return columns_[Index(x, z)].ceiling_anchor;
}
double SpeleothemField::FloorAnchor(int x, int z) const {
  return columns_[Index(x, z)].floor_anchor;
}

bool SpeleothemField::AnyFormation(glm::ivec2 lo, glm::ivec2 hi) const {
  const glm::ivec2 a = glm::clamp(lo, lo_, hi_) - lo_, b = glm::clamp(hi, lo_, hi_) - lo_;
  if (a.x >= b.x || a.y >= b.y) return false;
  const size_t w1 = static_cast<size_t>(hi_.x - lo_.x) + 1;
  auto at = [&](int x, int z) { return formation_sum_[static_cast<size_t>(z) * w1 + x]; };
  return at(b.x, b.y) - at(a.x, b.y) - at(b.x, a.y) + at(a.x, a.y) > 0;
}

}  // namespace cave
