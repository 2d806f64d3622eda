#include "common/surface/lattice_mesh.h"

namespace cave {

Mesh LatticeMesh::ToMesh() const {
  Mesh mesh;
  mesh.positions.reserve(vertices.size());
  for (const SurfaceVertex& v : vertices) mesh.positions.push_back(glm::dvec3(v.key2) * 0.5);
  mesh.triangles = triangles;
  return mesh;
}

}  // namespace cave
