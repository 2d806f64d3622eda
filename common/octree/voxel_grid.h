// A dense bit-per-voxel occupancy grid (1 = stone). Used for a chunk's classification
// window (filled from the shared brick cache, common/world/brick_cache.h, and cleaned in
// place), the final classification the surface stage reads (manifold splitting), and as
// the plain-array reference the octree is checked against.
//
// Bit layout: rows along x, each padded to whole 64-bit words: voxel (x, y, z) is bit
// x % 64 of word (y + ny * z) * words_per_row() + x / 64. A run along x is contiguous,
// and word-level passes (cleanup, faces) read and write whole rows. Padding bits past nx
// are always 0.
//
// Thread safety: concurrent reads are safe; writes need exclusive access.
#pragma once

#include <cassert>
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

  // Makes this an nx * ny * nz grid all set to `stone`, reusing the storage (scratch
  // grids keep their capacity from chunk to chunk). Precondition: all dims > 0.
  void Assign(int nx, int ny, int nz, bool stone);

  // Makes this a copy of the box [lo, lo + size) of `src`, reusing the storage.
  // Precondition (asserted): the box lies inside src, all sizes > 0.
  void AssignBox(const VoxelGrid& src, const glm::ivec3& lo, const glm::ivec3& size);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  size_t size() const { return static_cast<size_t>(nx_) * ny_ * nz_; }

  bool InBounds(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < nx_ && y < ny_ && z < nz_;
  }
  // Precondition (asserted): InBounds.
  bool Get(int x, int y, int z) const {
    assert(InBounds(x, y, z));
    return (Row(y, z)[x >> 6] >> (x & 63)) & 1;
  }
  void Set(int x, int y, int z, bool stone) {
    assert(InBounds(x, y, z));
    uint64_t& word = MutableRow(y, z)[x >> 6];
    const uint64_t mask = uint64_t{1} << (x & 63);
    word = stone ? word | mask : word & ~mask;
  }
  // Stone outside the grid: the model's outside counts as stone (thesis 3.3 closure).
  bool GetOrStone(int x, int y, int z) const { return !InBounds(x, y, z) || Get(x, y, z); }

  // Row (y, z): words_per_row() words, bit x % 64 of word x / 64 for voxel x.
  // Precondition (asserted): 0 <= y < ny, 0 <= z < nz. Writers keep the padding bits 0.
  int words_per_row() const { return words_per_row_; }
  const uint64_t* Row(int y, int z) const { return bits_.data() + RowIndex(y, z); }
  uint64_t* MutableRow(int y, int z) { return bits_.data() + RowIndex(y, z); }

  // Sets every voxel of the box [x0, x0+s) x [y0, y0+s) x [z0, z0+s) (clipped).
  void FillCube(int x0, int y0, int z0, int s, bool stone);

  size_t CountStone() const;
  bool operator==(const VoxelGrid& other) const = default;

 private:
  size_t RowIndex(int y, int z) const {
    return (static_cast<size_t>(y) + static_cast<size_t>(ny_) * static_cast<size_t>(z)) *
           static_cast<size_t>(words_per_row_);
  }

  int nx_ = 0, ny_ = 0, nz_ = 0;
  int words_per_row_ = 0;
  std::vector<uint64_t> bits_;
};

}  // namespace cave
