#include "common/surface/lattice_mesh.h"

namespace cave {

Mesh LatticeMesh::ToMesh() const {
  Mesh mesh;
  ToMesh(&mesh);
  return mesh;
}

void LatticeMesh::ToMesh(Mesh* out) const {
  out->positions.clear();
  out->normals.clear();
  out->positions.reserve(vertices.size());
  for (const SurfaceVertex& v : vertices) out->positions.push_back(glm::dvec3(v.key2) * 0.5);
  out->triangles = triangles;
}

}  // namespace cave
