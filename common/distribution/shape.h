// Foundation primitives of the distribution function (thesis 3.1: "basic volumetric 3D
// shapes like spheres, ellipses, cuboids, cylinders ... connected and composited
// together to form entire cave systems").
//
// Every shape maps a point to a normalised distance t: 0 at its core, 1 on its surface,
// > 1 outside. The distribution function clamps t to [0, 1] before the bias (Fig. 3.2).
// Shapes are plain values; all functions are pure and thread-safe.
#pragma once

#include <variant>
#include <vector>

#include <glm/vec3.hpp>

namespace cave {

// t = |P - C| / R (thesis 3.1, the sphere-based cave of Fig. 3.24).
struct Sphere {
  glm::dvec3 center{0.0};
  double radius = 1.0;
};

// t = |(P - C) / radii|: a sphere stretched per axis; t is not a Euclidean distance.
struct Ellipsoid {
  glm::dvec3 center{0.0};
  glm::dvec3 radii{1.0};
};

// t = max_i |P_i - C_i| / half_i: the "cubic based" cave of Fig. 3.25.
struct Box {
  glm::dvec3 center{0.0};
  glm::dvec3 half_extents{1.0};
};

// A vertical-or-not shaft: t = max(radial / radius, |axial| / half_length) around the
// axis through `center` along unit vector `axis`.
struct Cylinder {
  glm::dvec3 center{0.0};
  glm::dvec3 axis{0.0, 1.0, 0.0};  // unit length (asserted in NormalisedDistance)
  double half_length = 1.0;
  double radius = 1.0;
};

// A tunnel segment: t = distance(P, segment AB) / radius.
struct Capsule {
  glm::dvec3 a{0.0};
  glm::dvec3 b{0.0};
  double radius = 1.0;
};

using Shape = std::variant<Sphere, Ellipsoid, Box, Cylinder, Capsule>;

// The normalised distance t >= 0 of `p` to `shape` (unclamped).
double NormalisedDistance(const Shape& shape, const glm::dvec3& p);

// A point of the shape's core (t == 0 there); a natural air seed (thesis 3.3).
glm::dvec3 CorePoint(const Shape& shape);

// Bound on |grad t| over space, so that |t(p) - t(q)| <= bound * |p - q|. Used to settle
// whole octree nodes without sampling (DESIGN.md, Classify).
double NormalisedDistanceLipschitz(const Shape& shape);

// Axis-aligned bounds of the set t <= 1.
void ShapeBounds(const Shape& shape, glm::dvec3* lo, glm::dvec3* hi);

// A union of shapes: t = min over shapes (a point is as deep in the cave as its deepest
// primitive makes it). An empty foundation has t = +infinity everywhere (all stone).
struct Foundation {
  std::vector<Shape> shapes;

  double NormalisedDistance(const glm::dvec3& p) const;
};

}  // namespace cave
