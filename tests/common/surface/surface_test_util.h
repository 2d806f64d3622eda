// Test helper: the chapter 3 pipeline on a hand-made voxel grid, up to the surface mesh.
#pragma once

#include <bit>

#include "common/octree/flood_fill.h"
#include "common/octree/octree_builder.h"
#include "common/octree/voxel_grid.h"
#include "common/surface/boundary_face.h"
#include "common/surface/boundary_mesh.h"

namespace cave::testing {

struct SurfaceResult {
  VoxelGrid final_grid;
  std::vector<BoundaryFace> faces;
  LatticeMesh mesh;
  BoundaryMeshStats stats;
  bool seeded = false;
};

// Builds the octree of cubic grid `raw` (edge a power of two), fills air from the leaf
// nearest `air_seed`, and meshes the boundary.
inline SurfaceResult SurfaceOf(const VoxelGrid& raw, glm::ivec3 air_seed, bool patch = true) {
  SurfaceResult r;
  const int depth = 1 + std::countr_zero(static_cast<unsigned>(raw.nx()));
  Octree tree = BuildOctree(
      depth, [&](int x, int y, int z) { return raw.Get(x, y, z); }, false, nullptr);
  r.seeded = FloodFillAir(&tree, NearestAirLeaf(tree, air_seed)).seeded;
  r.final_grid = Rasterize(tree);
  r.faces = CollectBoundaryFaces(tree, glm::ivec3(0));
  r.mesh = BuildBoundaryMesh(r.faces, Occupancy{&r.final_grid, glm::ivec3(0)}, patch, &r.stats);
  return r;
}

}  // namespace cave::testing
