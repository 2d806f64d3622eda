// A chunk's key: its level and its integer position in that level's grid of chunks.
//
// Chunks form an octree over the world (DESIGN.md, Levels of detail): a level-l chunk
// has chunk_size^3 voxels of 2^l level-0 voxels each, so chunk (x, y, z) at level l
// covers the level-0 voxels [x, x + 1) * S * 2^l on each axis (S = chunk size in
// voxels), i.e. the level-0 chunks [x * 2^l, (x + 1) * 2^l). Level 0 is the finest.
#pragma once

#include <compare>
#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

namespace cave {

// Levels 0..kMaxLevel exist: a level-8 chunk of 32^3 voxels of 0.5 m spans 4 km, beyond
// any world the spec checks accept at that resolution, and 2^8 keeps every level-0
// voxel coordinate of a chunk corner well inside int32.
inline constexpr int kMaxLevel = 8;

struct ChunkKey {
  int32_t x = 0, y = 0, z = 0;
  int32_t level = 0;

  constexpr ChunkKey() = default;
  constexpr ChunkKey(int32_t kx, int32_t ky, int32_t kz, int32_t klevel = 0)
      : x(kx), y(ky), z(kz), level(klevel) {}

  // Order: x, then y, then z, then level (so level-0 keys keep their order).
  friend auto operator<=>(const ChunkKey&, const ChunkKey&) = default;
  // The chunk's lowest voxel in its own level's voxels.
  glm::ivec3 Origin(int chunk_size) const { return glm::ivec3(x, y, z) * chunk_size; }
  // The chunk's lowest corner in level-0 voxels.
  glm::ivec3 Origin0(int chunk_size) const { return glm::ivec3(x, y, z) * (chunk_size << level); }
  // The level-(level + 1) chunk that contains this one (floor division).
  ChunkKey Parent() const { return {x >> 1, y >> 1, z >> 1, level + 1}; }
  std::string ToString() const {
    std::string s = "(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z);
    if (level != 0) s += " @" + std::to_string(level);
    return s + ")";
  }
};

// The 26 neighbour directions of a chunk (each component in -1..1, not all 0) as bits
// of a neighbour mask: bit (dx + 1) + 3 (dy + 1) + 9 (dz + 1), less one past the centre
// (13), so the bits run 0..25 in z, y, x order.
inline constexpr uint32_t kAllNeighbours = (1u << 26) - 1;
inline int NeighbourBit(const glm::ivec3& d) {
  const int i = (d.x + 1) + 3 * (d.y + 1) + 9 * (d.z + 1);
  return i > 13 ? i - 1 : i;
}
inline glm::ivec3 NeighbourDirection(int bit) {
  const int i = bit >= 13 ? bit + 1 : bit;
  return glm::ivec3(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
}

}  // namespace cave
