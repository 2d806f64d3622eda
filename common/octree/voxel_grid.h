// A dense bit-per-voxel occupancy grid (1 = stone). Used as the plain-array reference
// the octree is checked against, for the final classification that the surface stage
// reads (manifold splitting), and later for cached raw occupancy per chunk.
//
// Bit layout: voxel (x, y, z) is bit (x + nx * (y + ny * z)) of a packed uint64_t array,
// so a run along x is contiguous.
//
// Thread safety: concurrent reads are safe; writes need exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cave {

class VoxelGrid {
 public:
  VoxelGrid() = default;
  // A grid of nx * ny * nz voxels, all set to `stone`. Precondition: all dims > 0.
  VoxelGrid(int nx, int ny, int nz, bool stone = false);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  size_t size() const { return static_cast<size_t>(nx_) * ny_ * nz_; }

  bool InBounds(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < nx_ && y < ny_ && z < nz_;
  }
  // Precondition (asserted): InBounds.
  bool Get(int x, int y, int z) const;
  void Set(int x, int y, int z, bool stone);
  // Stone outside the grid: the model's outside counts as stone (thesis 3.3 closure).
  bool GetOrStone(int x, int y, int z) const { return !InBounds(x, y, z) || Get(x, y, z); }

  // Sets every voxel of the box [x0, x0+s) x [y0, y0+s) x [z0, z0+s) (clipped).
  void FillCube(int x0, int y0, int z0, int s, bool stone);

  size_t CountStone() const;
  bool operator==(const VoxelGrid& other) const = default;

 private:
  size_t Index(int x, int y, int z) const {
    return static_cast<size_t>(x) + static_cast<size_t>(nx_) * (y + static_cast<size_t>(ny_) * z);
  }

  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint64_t> bits_;
};

}  // namespace cave
