#include "common/chunk/surface_projection.h"

#include <cassert>
#include <cmath>

namespace cave {

void ProjectOntoSurface(const WorldField& field, const glm::dvec3* q, const glm::dvec3* n,
                        size_t count, int steps, glm::dvec3* out, ProjectionScratch* scratch) {
  assert(steps >= 0);
  ProjectionScratch& s = *scratch;
  // Round 0 asks both ends of every segment; each later round the midpoints of the
  // segments still bracketing a crossing. Per segment the points and the expressions are
  // the scalar bisection's (lo, hi start at -0.5, 0.5; mid = 0.5 (lo + hi)).
  s.points.resize(2 * count);
  s.stone.resize(2 * count);
  for (size_t i = 0; i < count; ++i) {
    s.points[2 * i] = q[i] + -0.5 * n[i];
    s.points[2 * i + 1] = q[i] + 0.5 * n[i];
  }
  field.IsStoneAtLattice(s.points.data(), 2 * count, s.stone.data(), &s.field);
  s.active.clear();
  s.lo.assign(count, -0.5);
  s.hi.assign(count, 0.5);
  s.lo_stone.resize(count);
  for (size_t i = 0; i < count; ++i) {
    s.lo_stone[i] = s.stone[2 * i];
    if (s.stone[2 * i + 1] == s.stone[2 * i]) {
      out[i] = q[i];
    } else {
      s.active.push_back(static_cast<uint32_t>(i));
    }
  }
  const size_t active = s.active.size();
  for (int step = 0; step < steps; ++step) {
    for (size_t k = 0; k < active; ++k) {
      const uint32_t i = s.active[k];
      s.points[k] = q[i] + (0.5 * (s.lo[i] + s.hi[i])) * n[i];
    }
    field.IsStoneAtLattice(s.points.data(), active, s.stone.data(), &s.field);
    for (size_t k = 0; k < active; ++k) {
      const uint32_t i = s.active[k];
      const double mid = 0.5 * (s.lo[i] + s.hi[i]);
      if (s.stone[k] == s.lo_stone[i]) {
        s.lo[i] = mid;
      } else {
        s.hi[i] = mid;
      }
    }
  }
  for (uint32_t i : s.active) out[i] = q[i] + (0.5 * (s.lo[i] + s.hi[i])) * n[i];
}

}  // namespace cave
