// The boundary surface as a triangle mesh (thesis 3.3, Table 3.5, Fig. 3.19), made
// conforming by the crack patching of 4.2 and a closed, oriented 2-manifold by the
// corner-fan rule of corner_fans.h.
//
// Each boundary face is a quad of its four corners, counter-clockwise seen from the air,
// cut along its 0-2 diagonal. With `patch`, every lattice point of a face's edge where
// any face has a corner (a T-junction, Fig. 4.3) is found on integer keys, never by
// float comparison, and the face's triangles are split through them (crack_patch.h,
// Figs. 4.5-4.7). Fig. 4.4 finds those points by recursive midpoint search; we query all
// corners on the edge's line instead, because the midpoint property the search relies
// on fails where the faces across an edge cover only part of it (see EdgePoints). The
// same pass inserts the per-air-side midpoints of alternating edges, which keeps such an
// edge's two pairs of faces from sharing one edge.
//
// Without `patch` faces are two triangles each: smoothing then opens the cracks of
// Fig. 4.1, which is what `cave-client model --no-patch` shows.
//
// Thread safety: pure; reads the occupancy only.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/surface/boundary_face.h"
#include "common/surface/lattice_mesh.h"
#include "common/surface/occupancy.h"

namespace cave {

struct BoundaryMeshStats {
  uint64_t faces = 0;
  uint64_t triangles_before_patch = 0;   // two per face
  uint64_t tjunctions_split = 0;         // T-junction points inserted into face edges
  uint64_t alternating_edge_splits = 0;  // per-air-side midpoints inserted
};

// Precondition (asserted): `faces` are the boundary of `occupancy`'s classification,
// i.e. each separates a stone voxel from an air voxel across its whole area.
// If `triangle_face` is given it receives, for every output triangle, the index of the
// face it came from (triangles come in face order).
LatticeMesh BuildBoundaryMesh(const std::vector<BoundaryFace>& faces, const Occupancy& occupancy,
                              bool patch, BoundaryMeshStats* stats,
                              std::vector<uint32_t>* triangle_face = nullptr);

// Working buffers of BuildBoundaryMesh, kept by a caller that meshes many times (one
// per thread, e.g. a chunk pipeline) so that once they have grown to a chunk's needs
// no call allocates. The contents are meaningless between calls.
struct BoundaryMeshScratch {
  std::vector<glm::ivec3> corner_points;
  std::vector<uint64_t> corner_bits;
  std::vector<int16_t> config;
  std::vector<std::array<SurfaceVertex, 3>> keyed;
  std::vector<SurfaceVertex> local;
  std::vector<Triangle> tris;
  std::array<std::vector<uint32_t>, 4> edge;
  std::vector<int> line;
  std::vector<uint64_t> packed, packed2;
  std::vector<uint32_t> slots, slots2, count, index;
};

// The same mesh as above, written into *out (its storage reused) with `scratch`'s
// buffers. Neither pointer may be null; *out, *scratch and *triangle_face (if given)
// are distinct objects owned by the caller.
void BuildBoundaryMesh(const std::vector<BoundaryFace>& faces, const Occupancy& occupancy,
                       bool patch, BoundaryMeshStats* stats, std::vector<uint32_t>* triangle_face,
                       BoundaryMeshScratch* scratch, LatticeMesh* out);

}  // namespace cave
