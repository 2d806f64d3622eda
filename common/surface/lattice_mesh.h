// The surface mesh before smoothing, with integer vertex identities.
//
// Keys are in half-voxel units (twice the lattice coordinate) so that the midpoints
// inserted on alternating edges (corner_fans.h) are integers too. A vertex is a key plus
// a copy id: copies 0..11 are the fans at a lattice corner (CornerFan), copies 16 + c
// are the per-air-side midpoints of an alternating edge (c names the air voxel).
// Vertices are sorted by (key, copy), so a vertex's index is canonical: the same
// surface always gets the same numbering, and neighbours summed in index order are
// summed in lattice-key order (determinism of the smoothing, DESIGN.md).
#pragma once

#include <compare>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/mesh/mesh.h"

namespace cave {

struct SurfaceVertex {
  glm::ivec3 key2{0};  // 2 * lattice position
  uint8_t copy = 0;

  friend auto operator<=>(const SurfaceVertex& a, const SurfaceVertex& b) {
    if (auto c = a.key2.x <=> b.key2.x; c != 0) return c;
    if (auto c = a.key2.y <=> b.key2.y; c != 0) return c;
    if (auto c = a.key2.z <=> b.key2.z; c != 0) return c;
    return a.copy <=> b.copy;
  }
  friend bool operator==(const SurfaceVertex& a, const SurfaceVertex& b) = default;
};

inline constexpr uint8_t kMidpointCopyBase = 16;

struct LatticeMesh {
  std::vector<SurfaceVertex> vertices;  // sorted, unique
  std::vector<Triangle> triangles;      // CCW seen from the air

  // Positions in lattice units (key2 / 2), no normals.
  Mesh ToMesh() const;
  // The same into *out, reusing its storage (normals cleared).
  void ToMesh(Mesh* out) const;
};

}  // namespace cave
