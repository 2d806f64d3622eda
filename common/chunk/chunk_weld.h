// Welding a set of chunks into one mesh, and checking the seams (DESIGN.md, Contracts:
// Seamlessness). Vertices of different chunks are the same vertex exactly when their
// world fixed-point positions and copy ids are equal (chunk_mesh.h).
//
// Thread safety: pure.
#pragma once

#include <cstdint>
#include <vector>

#include "common/chunk/chunk_mesh.h"
#include "common/mesh/mesh.h"
#include "common/mesh/mesh_validation.h"

namespace cave {

struct WeldedRegion {
  Mesh mesh;                             // metres; normals from the first chunk holding each vertex
  std::vector<uint32_t> triangle_chunk;  // index into the input list, per triangle
};

// Does not keep the pointers. Chunks must have distinct keys and one chunk size; they may
// be of mixed levels (a cover: none overlapping another).
WeldedRegion WeldChunks(const std::vector<const ChunkMesh*>& chunks, double voxel_size);

struct RegionReport {
  MeshReport mesh;                 // the welded set as one mesh
  size_t interior_open_edges = 0;  // open edges not on the set's outer boundary: cracks
  size_t outer_open_edges = 0;     // open edges where a neighbouring chunk is not in the set
  size_t interior_nonmanifold_vertices = 0;  // pinched vertices away from the outer boundary
  // Vertices held by several chunks whose encoded normals differ between them (a seam in
  // the shading, not in the surface: not part of seamless()).
  size_t normal_mismatches = 0;

  // Closed and manifold except on the outer boundary: no cracks, no edge used by more
  // than two triangles or twice in one direction, no degenerate or duplicate triangle,
  // no pinched vertex inside.
  bool seamless() const {
    return interior_open_edges == 0 && interior_nonmanifold_vertices == 0 &&
           mesh.nonmanifold_edges == 0 && mesh.inconsistent_edges == 0 &&
           mesh.degenerate_triangles == 0 && mesh.duplicate_triangles == 0 &&
           mesh.triangles_out_of_range == 0;
  }
};

RegionReport ValidateRegion(const std::vector<const ChunkMesh*>& chunks, double voxel_size);

}  // namespace cave
