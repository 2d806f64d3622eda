// A plain indexed triangle mesh: the hand-off format between the surface pipeline,
// validation, writers and the renderer.
//
// Ownership: a Mesh owns its arrays; functions that take `const Mesh&` never keep a
// reference past the call. Thread safety: a const Mesh may be read from any number of
// threads at once.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cave {

using Triangle = std::array<uint32_t, 3>;

struct Mesh {
  // Vertex positions in model (lattice) units.
  std::vector<glm::dvec3> positions;
  // Unit vertex normals; either empty (unknown) or one per position.
  std::vector<glm::dvec3> normals;
  // Triangles, counter-clockwise seen from the front. The front faces the air: the
  // geometric normal (b - a) x (c - a) points from stone into air.
  std::vector<Triangle> triangles;
};

}  // namespace cave
