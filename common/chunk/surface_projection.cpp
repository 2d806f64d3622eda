#include "common/chunk/surface_projection.h"

#include <cassert>
#include <cmath>
#include <limits>

namespace cave {

glm::dvec3 ProjectOntoSurface(const WorldField& field, const glm::dvec3& q, const glm::dvec3& n,
                              int steps, std::vector<uint32_t>* candidates) {
  assert(steps >= 0);
  double lo = -0.5, hi = 0.5;
  const bool lo_stone = field.IsStoneAtLattice(q + lo * n, candidates);
  if (field.IsStoneAtLattice(q + hi * n, candidates) == lo_stone) return q;
  for (int i = 0; i < steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (field.IsStoneAtLattice(q + mid * n, candidates) == lo_stone) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return q + (0.5 * (lo + hi)) * n;
}

double SurfaceResidual(const WorldField& field, const glm::dvec3& q, const glm::dvec3& n,
                       double reach, int steps) {
  assert(reach > 0);
  std::vector<uint32_t> candidates;
  const bool at_q = field.IsStoneAtLattice(q, &candidates);
  constexpr double kStep = 1.0 / 16;
  for (double d = kStep; d <= reach + 1e-12; d += kStep) {
    for (double sign : {1.0, -1.0}) {
      if (field.IsStoneAtLattice(q + (sign * d) * n, &candidates) == at_q) continue;
      double in = sign * (d - kStep), out = sign * d;
      for (int i = 0; i < steps; ++i) {
        const double mid = 0.5 * (in + out);
        if (field.IsStoneAtLattice(q + mid * n, &candidates) == at_q) {
          in = mid;
        } else {
          out = mid;
        }
      }
      return 0.5 * (in + out);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace cave
