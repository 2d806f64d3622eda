// A chunk's surface as it travels: integer fixed-point positions, compact normals,
// indices, and the vertex copy ids that tell apart vertices sharing a lattice point.
//
// Positions are quantised in world space and then made chunk-relative in integers
// (DESIGN.md, Seams): q = round(x * kPositionScale) - origin * kPositionScale per axis,
// x in voxel-lattice units. Two chunks that compute a border vertex compute the same
// double, hence the same q, so the client welds chunks by exact equality of
// (world q, copy). kPositionScale = 1024 (a power of two, so the scaling is exact)
// gives 1/1024 voxel = 0.5 mm at 0.5 m voxels, far below anything visible, and a chunk
// of up to 128 voxels plus its margin stays well inside int32.
//
// Normals are octahedral-encoded (Cigolle et al. 2014) in two int16: 4 bytes per normal
// with an angular error under 0.01 degrees.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/gtc/type_precision.hpp>
#include <glm/vec3.hpp>

#include "common/chunk/chunk_key.h"
#include "common/mesh/mesh.h"

namespace cave {

inline constexpr int64_t kPositionScale = 1024;

struct ChunkMesh {
  ChunkKey key;
  int chunk_size = 0;
  std::vector<glm::ivec3> positions;  // chunk-relative fixed point
  std::vector<uint32_t> normals;      // octahedral, x in the low 16 bits
  std::vector<uint8_t> copies;        // vertex copy ids (lattice_mesh.h)
  // Per vertex, which of the chunk's faces its lattice point lies on: bit 2a for the
  // face at the chunk's low end of axis a, bit 2a+1 for its high end. A validator uses
  // it to tell the open edges of a set of chunks' outer boundary from cracks.
  std::vector<uint8_t> border;
  std::vector<Triangle> triangles;

  bool empty() const { return triangles.empty(); }
  // World-space fixed-point position of vertex i.
  glm::i64vec3 WorldPosition(size_t i) const;
  // A plain mesh in world metres (positions / kPositionScale * voxel_size).
  Mesh ToMesh(double voxel_size) const;
};

// Puts `mesh` in canonical order: vertices renumbered by first use (triangles in order,
// corners in order; vertices no triangle uses keep their order after the used ones), then
// each triangle rotated so that its smallest index comes first (winding kept). The
// triangle order is not changed. meshoptimizer's index codec keeps triangle order and
// winding but may rotate a triangle's corners, so a decoder restores this rotation and
// reproduces the canonical bytes exactly (chunk_codec.h); first-use numbering keeps the
// index codec's "next vertex" case common and the vertex codec's deltas between
// neighbours small. Idempotent.
void CanonicalizeOrder(ChunkMesh* mesh);

uint32_t EncodeOctahedral(const glm::dvec3& unit);
glm::dvec3 DecodeOctahedral(uint32_t packed);

}  // namespace cave
