// Vertex normals of thesis 4.3, eq. 4.2: the sum of the unit normals of the triangles
// around a vertex, each weighted by the inverse of the triangle's area, normalised.
//
// The thesis weights by inverse area so that a vertex's normal does not lean toward the
// side with more (smaller) triangles; kArea (the plain cross-product sum) is offered as
// the usual alternative. Triangles of zero area contribute nothing; a vertex with no
// usable triangle gets (0, 0, 0). Contributions are summed in a canonical triangle
// order, so the result does not depend on the order of mesh.triangles.
//
// Thread safety: pure.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "common/mesh/mesh.h"

namespace cave {

enum class NormalWeighting { kInverseArea, kArea };

// One unit normal per position of `mesh`, facing the same side as its triangles' fronts.
std::vector<glm::dvec3> ComputeVertexNormals(
    const Mesh& mesh, NormalWeighting weighting = NormalWeighting::kInverseArea);

// Working buffers of ComputeVertexNormals for a caller that computes many (one per
// thread); contents meaningless between calls.
struct NormalsScratch {
  std::vector<uint32_t> start, fill;
  std::vector<Triangle> order;
};

// The same normals into *out (its storage reused), with `scratch`'s buffers.
void ComputeVertexNormals(const Mesh& mesh, NormalWeighting weighting, NormalsScratch* scratch,
                          std::vector<glm::dvec3>* out);

}  // namespace cave
