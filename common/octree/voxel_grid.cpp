#include "common/octree/voxel_grid.h"

#include <algorithm>
#include <bit>
#include <cassert>

namespace cave {

VoxelGrid::VoxelGrid(int nx, int ny, int nz, bool stone) {
  Assign(nx, ny, nz, stone);
}

void VoxelGrid::Assign(int nx, int ny, int nz, bool stone) {
  assert(nx > 0 && ny > 0 && nz > 0);
  nx_ = nx;
  ny_ = ny;
  nz_ = nz;
  words_per_row_ = (nx + 63) / 64;
  bits_.assign(
      static_cast<size_t>(ny) * static_cast<size_t>(nz) * static_cast<size_t>(words_per_row_),
      stone ? ~uint64_t{0} : 0);
  if (stone && nx % 64 != 0) {
    const uint64_t last = (uint64_t{1} << (nx % 64)) - 1;
    for (size_t w = static_cast<size_t>(words_per_row_) - 1; w < bits_.size(); w += words_per_row_)
      bits_[w] = last;
  }
}

void VoxelGrid::AssignBox(const VoxelGrid& src, const glm::ivec3& lo, const glm::ivec3& size) {
  assert(lo.x >= 0 && lo.y >= 0 && lo.z >= 0 && lo.x + size.x <= src.nx_ &&
         lo.y + size.y <= src.ny_ && lo.z + size.z <= src.nz_);
  Assign(size.x, size.y, size.z, false);
  const int shift = lo.x & 63, first = lo.x >> 6;
  const int src_words = (lo.x + size.x + 63) / 64 - first;  // source words the box touches
  const uint64_t last = size.x % 64 == 0 ? ~uint64_t{0} : (uint64_t{1} << (size.x % 64)) - 1;
  for (int z = 0; z < size.z; ++z)
    for (int y = 0; y < size.y; ++y) {
      const uint64_t* s = src.Row(lo.y + y, lo.z + z) + first;
      uint64_t* d = MutableRow(y, z);
      for (int w = 0; w < words_per_row_; ++w) {
        uint64_t v = s[w] >> shift;
        if (shift != 0 && w + 1 < src_words) v |= s[w + 1] << (64 - shift);
        d[w] = v;
      }
      d[words_per_row_ - 1] &= last;
    }
}

void VoxelGrid::FillCube(int x0, int y0, int z0, int s, bool stone) {
  const int xa = std::max(x0, 0), xb = std::min(x0 + s, nx_);
  const int ya = std::max(y0, 0), yb = std::min(y0 + s, ny_);
  const int za = std::max(z0, 0), zb = std::min(z0 + s, nz_);
  for (int z = za; z < zb; ++z)
    for (int y = ya; y < yb; ++y)
      for (int x = xa; x < xb; ++x) Set(x, y, z, stone);
}

size_t VoxelGrid::CountStone() const {
  size_t n = 0;
  for (uint64_t w : bits_) n += static_cast<size_t>(std::popcount(w));
  return n;
}

}  // namespace cave
