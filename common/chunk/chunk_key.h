// A chunk's key: its integer position in the grid of chunks. Chunk (x, y, z) covers the
// world voxels [x, x + 1) * S ... on each axis, S = chunk size in voxels.
#pragma once

#include <compare>
#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

namespace cave {

struct ChunkKey {
  int32_t x = 0, y = 0, z = 0;

  friend auto operator<=>(const ChunkKey&, const ChunkKey&) = default;
  glm::ivec3 Origin(int chunk_size) const { return glm::ivec3(x, y, z) * chunk_size; }
  std::string ToString() const {
    return "(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ")";
  }
};

}  // namespace cave
