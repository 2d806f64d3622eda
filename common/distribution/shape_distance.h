// The normalised distance of each shape type (shape.h), inline, so that the variant
// dispatch can be hoisted out of tight loops over many points (world_field.cpp resolves
// each candidate primitive once per block and evaluates its points with the concrete
// type). NormalisedDistance(const Shape&, p) is these same functions behind std::visit:
// the same operations in the same order, so both paths give the same bits.
//
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/distribution/shape.h"

namespace cave {

inline double ShapeDistance(const Sphere& s, const glm::dvec3& p) {
  return glm::length(p - s.center) / s.radius;
}
inline double ShapeDistance(const Ellipsoid& e, const glm::dvec3& p) {
  return glm::length((p - e.center) / e.radii);
}
inline double ShapeDistance(const Box& b, const glm::dvec3& p) {
  const glm::dvec3 d = glm::abs(p - b.center) / b.half_extents;
  return std::max({d.x, d.y, d.z});
}
inline double ShapeDistance(const Cylinder& c, const glm::dvec3& p) {
  assert(std::abs(glm::length(c.axis) - 1.0) < 1e-9);
  const glm::dvec3 d = p - c.center;
  const double axial = glm::dot(d, c.axis);
  const double radial = glm::length(d - axial * c.axis);
  return std::max(radial / c.radius, std::abs(axial) / c.half_length);
}
inline double ShapeDistance(const Capsule& c, const glm::dvec3& p) {
  const glm::dvec3 ab = c.b - c.a;
  const double len2 = glm::dot(ab, ab);
  const double s = len2 > 0.0 ? std::clamp(glm::dot(p - c.a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (c.a + s * ab)) / c.radius;
}

}  // namespace cave
