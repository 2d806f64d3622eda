// The canonical byte encoding of a chunk mesh and its content hash.
//
// Layout (all little endian):
//   "CVCH"  magic, u32 generator version, i32 key x, y, z, u32 chunk size | level << 24
//   (level 0: the plain chunk size, so level-0 bytes are those before levels existed),
//   u32 vertex count V, u32 triangle count T,
//   V x (i32 x, i32 y, i32 z)   fixed-point positions: 1/kPositionScale = 1/1024 voxel,
//                               relative to the chunk's origin (key * chunk size voxels),
//                               in level-0 voxels whatever the chunk's level
//   V x u32                     octahedral normals: x in the low 16 bits, y in the high,
//                               each an int16 snorm (value / 32767; chunk_mesh.h)
//   V x u8                      copy ids (vertices sharing a lattice point)
//   V x u8                      border masks: bit 2a = on the chunk's low face of axis a
//                               (x 0, y 1, z 2), bit 2a + 1 = on its high face
//   T x (u32, u32, u32)         indices, counter-clockwise seen from the air
// Welding: two chunks' vertices are one vertex exactly when their world fixed-point
// positions and copy ids are equal (chunk_weld.h); protocol.proto says the same.
// The hash is XXH3-64 of these bytes: equal chunks have equal hashes on every machine,
// and a changed world or generator changes them. Triangles are in face order and the
// mesh in canonical order (chunk_mesh.h CanonicalizeOrder: vertices by first use, each
// triangle smallest index first), so the encoding is a function of the chunk.
//
// Thread safety: pure.
#pragma once

#include <cstdint>
#include <string>

#include "common/base/expected.h"
#include "common/chunk/chunk_mesh.h"

namespace cave {

std::string EncodeChunk(const ChunkMesh& mesh, uint32_t generator_version);

// Parses an encoding, setting *generator_version on success; the reason for anything
// malformed (bad magic, sizes that do not add up, counts above `max_triangles`, indices
// out of range). Input is untrusted.
Expected<ChunkMesh> DecodeChunk(const std::string& bytes, uint32_t* generator_version,
                                uint64_t max_triangles = 1u << 22);

uint64_t HashBytes(const std::string& bytes);
inline uint64_t ChunkHash(const ChunkMesh& mesh, uint32_t generator_version) {
  return HashBytes(EncodeChunk(mesh, generator_version));
}

}  // namespace cave
