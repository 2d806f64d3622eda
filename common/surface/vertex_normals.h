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
// thread); between calls they hold the last mesh's canonical triangle order (`order`)
// and nothing else of use.
struct NormalsScratch {
  std::vector<uint32_t> start, fill;
  std::vector<Triangle> order;
};

// The same normals into *out (its storage reused), with `scratch`'s buffers. Leaves the
// canonical order of mesh.triangles in *scratch for RecomputeVertexNormals.
void ComputeVertexNormals(const Mesh& mesh, NormalWeighting weighting, NormalsScratch* scratch,
                          std::vector<glm::dvec3>* out);

// The normals of new `positions` (as many as before) of the mesh whose triangles the last
// ComputeVertexNormals call with `scratch` saw: the same bits as ComputeVertexNormals on
// that mesh with these positions, without sorting its triangles again (a chunk computes
// its normals twice over one triangle list, before and after moving its vertices).
// Precondition: the triangles are unchanged since that call (not checked).
void RecomputeVertexNormals(const std::vector<glm::dvec3>& positions, NormalWeighting weighting,
                            const NormalsScratch& scratch, std::vector<glm::dvec3>* out);

}  // namespace cave
