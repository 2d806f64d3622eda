// Triangle splitting that patches the cracks of thesis 4.2 (Figs. 4.5-4.7).
//
// A triangle ABC whose edges carry intersection points (vertices of neighbouring,
// smaller faces lying on its edges: T-junctions) is replaced by a fan of triangles that
// use every such point, so that smoothing cannot open a crack along the edge (Fig. 4.3).
// Split priority as in the thesis: BC first, then AB, then CA.
//
// The thesis's loops in Fig. 4.7 run "FOR i = 0 to count - 1" and read element i + 1,
// one past the end; we stop at count - 2.
//
// Thread safety: pure.
#pragma once

#include <cstdint>
#include <vector>

#include "common/mesh/mesh.h"

namespace cave {

// Appends to *out the triangles that replace (a, b, c). `ab`, `bc` and `ca` list the
// interior points of each edge in order from its first to its second vertex (empty if
// none). With all lists empty the result is (a, b, c) itself. Every output triangle has
// the orientation of (a, b, c), and none is degenerate if (a, b, c) is not and the points
// lie strictly inside their edges.
void SplitTriangle(uint32_t a, uint32_t b, uint32_t c, const std::vector<uint32_t>& ab,
                   const std::vector<uint32_t>& bc, const std::vector<uint32_t>& ca,
                   std::vector<Triangle>* out);

}  // namespace cave
