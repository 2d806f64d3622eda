#include "common/distribution/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "common/distribution/shape_distance.h"

namespace cave {

double NormalisedDistance(const Shape& shape, const glm::dvec3& p) {
  return std::visit([&](const auto& s) { return ShapeDistance(s, p); }, shape);
}

glm::dvec3 CorePoint(const Shape& shape) {
  struct Visitor {
    glm::dvec3 operator()(const Sphere& s) const { return s.center; }
    glm::dvec3 operator()(const Ellipsoid& e) const { return e.center; }
    glm::dvec3 operator()(const Box& b) const { return b.center; }
    glm::dvec3 operator()(const Cylinder& c) const { return c.center; }
    glm::dvec3 operator()(const Capsule& c) const { return 0.5 * (c.a + c.b); }
  };
  return std::visit(Visitor{}, shape);
}

double NormalisedDistanceLipschitz(const Shape& shape) {
  // Each t is a norm of an affine map of P divided by a length, so its gradient is
  // bounded by 1 / (the smallest length it divides by).
  struct Visitor {
    double operator()(const Sphere& s) const { return 1.0 / s.radius; }
    double operator()(const Ellipsoid& e) const {
      return 1.0 / std::min({e.radii.x, e.radii.y, e.radii.z});
    }
    double operator()(const Box& b) const {
      return 1.0 / std::min({b.half_extents.x, b.half_extents.y, b.half_extents.z});
    }
    double operator()(const Cylinder& c) const { return 1.0 / std::min(c.radius, c.half_length); }
    double operator()(const Capsule& c) const { return 1.0 / c.radius; }
  };
  return std::visit(Visitor{}, shape);
}

void ShapeBounds(const Shape& shape, glm::dvec3* lo, glm::dvec3* hi) {
  struct Visitor {
    glm::dvec3* lo;
    glm::dvec3* hi;
    void operator()(const Sphere& s) const {
      *lo = s.center - glm::dvec3(s.radius);
      *hi = s.center + glm::dvec3(s.radius);
    }
    void operator()(const Ellipsoid& e) const {
      *lo = e.center - e.radii;
      *hi = e.center + e.radii;
    }
    void operator()(const Box& b) const {
      *lo = b.center - b.half_extents;
      *hi = b.center + b.half_extents;
    }
    void operator()(const Cylinder& c) const {
      // The cylinder lies inside the capsule-like hull of its axis segment grown by the
      // radius; that box is tight enough for indexing.
      const glm::dvec3 e = glm::abs(c.axis) * c.half_length + glm::dvec3(c.radius);
      *lo = c.center - e;
      *hi = c.center + e;
    }
    void operator()(const Capsule& c) const {
      *lo = glm::min(c.a, c.b) - glm::dvec3(c.radius);
      *hi = glm::max(c.a, c.b) + glm::dvec3(c.radius);
    }
  };
  std::visit(Visitor{lo, hi}, shape);
}

double Foundation::NormalisedDistance(const glm::dvec3& p) const {
  double t = std::numeric_limits<double>::infinity();
  for (const Shape& s : shapes) t = std::min(t, cave::NormalisedDistance(s, p));
  return t;
}

}  // namespace cave
