#include "common/octree/voxel_grid.h"

#include <algorithm>
#include <bit>
#include <cassert>

namespace cave {

VoxelGrid::VoxelGrid(int nx, int ny, int nz, bool stone)
    : nx_(nx), ny_(ny), nz_(nz), bits_((size() + 63) / 64, stone ? ~uint64_t{0} : 0) {
  assert(nx > 0 && ny > 0 && nz > 0);
  if (stone && size() % 64 != 0) bits_.back() &= (uint64_t{1} << (size() % 64)) - 1;
}

bool VoxelGrid::Get(int x, int y, int z) const {
  assert(InBounds(x, y, z));
  const size_t i = Index(x, y, z);
  return (bits_[i >> 6] >> (i & 63)) & 1;
}

void VoxelGrid::Set(int x, int y, int z, bool stone) {
  assert(InBounds(x, y, z));
  const size_t i = Index(x, y, z);
  const uint64_t mask = uint64_t{1} << (i & 63);
  if (stone) {
    bits_[i >> 6] |= mask;
  } else {
    bits_[i >> 6] &= ~mask;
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
