// Read access to a final voxel classification placed in the lattice: voxel (x, y, z)
// of the lattice is voxel (x, y, z) - origin of the grid; everything outside the grid is
// stone (the outside of a model counts as stone, thesis 3.3).
//
// Does not own the grid; the grid must outlive it. Thread-safe for concurrent reads.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "common/octree/voxel_grid.h"

namespace cave {

struct Occupancy {
  const VoxelGrid* grid = nullptr;
  glm::ivec3 origin{0};
  // Optional, laid out like `grid`: the voxels that are a coarser level's voxels (the
  // coarse band of common/chunk/coarse_band.h: aligned 2^3 cubes). Outside it: none.
  const VoxelGrid* coarse = nullptr;

  bool Coarse(const glm::ivec3& v) const {
    if (coarse == nullptr) return false;
    const glm::ivec3 g = v - origin;
    return coarse->InBounds(g.x, g.y, g.z) && coarse->Get(g.x, g.y, g.z);
  }
  // Whether the unit edge from lattice point p along `axis` is half of a coarser
  // level's edge: its four voxels all lie in the coarse band.
  bool CoarseEdge(const glm::ivec3& p, int axis) const {
    if (coarse == nullptr) return false;
    const int c = (axis + 1) % 3, d = (axis + 2) % 3;
    for (int i = 0; i < 4; ++i) {
      glm::ivec3 v = p;
      v[c] -= i & 1;
      v[d] -= i >> 1;
      if (!Coarse(v)) return false;
    }
    return true;
  }

  bool Stone(const glm::ivec3& v) const {
    const glm::ivec3 g = v - origin;
    return grid->GetOrStone(g.x, g.y, g.z);
  }

  // The eight voxels around lattice point p as in corner_fans.h: bit
  // ox | oy << 1 | oz << 2 is voxel p - 1 + o, set when stone.
  uint8_t CornerConfig(const glm::ivec3& p) const {
    const glm::ivec3 g = p - 1 - origin;
    if (g.x >= 0 && g.y >= 0 && g.z >= 0 && g.x + 1 < grid->nx() && g.y + 1 < grid->ny() &&
        g.z + 1 < grid->nz()) {
      // All eight inside the grid: two bits from each of four rows.
      uint8_t config = 0;
      for (int yz = 0; yz < 4; ++yz) {
        const int oy = yz & 1, oz = yz >> 1;
        const uint64_t* row = grid->Row(g.y + oy, g.z + oz);
        for (int ox = 0; ox < 2; ++ox) {
          const int x = g.x + ox;
          if ((row[x >> 6] >> (x & 63)) & 1)
            config |= static_cast<uint8_t>(1u << (ox | oy << 1 | oz << 2));
        }
      }
      return config;
    }
    uint8_t config = 0;
    for (int o = 0; o < 8; ++o) {
      const glm::ivec3 v = p - 1 + glm::ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1);
      if (Stone(v)) config |= static_cast<uint8_t>(1u << o);
    }
    return config;
  }
};

}  // namespace cave
