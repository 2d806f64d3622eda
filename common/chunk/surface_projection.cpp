#include "common/chunk/surface_projection.h"

#include <cassert>
#include <cmath>

namespace cave {

glm::dvec3 ProjectOntoSurface(const WorldField& field, const glm::dvec3& q, const glm::dvec3& n,
                              int steps, WorldField::PointCache* cache) {
  assert(steps >= 0);
  double lo = -0.5, hi = 0.5;
  const bool lo_stone = field.IsStoneAtLattice(q + lo * n, cache);
  if (field.IsStoneAtLattice(q + hi * n, cache) == lo_stone) return q;
  for (int i = 0; i < steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (field.IsStoneAtLattice(q + mid * n, cache) == lo_stone) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return q + (0.5 * (lo + hi)) * n;
}

}  // namespace cave
