// The canonical byte encoding of a chunk mesh and its content hash.
//
// Layout (all little endian):
//   "CVCH"  magic, u32 generator version, i32 key x, y, z, u32 chunk size,
//   u32 vertex count V, u32 triangle count T,
//   V x (i32 x, i32 y, i32 z)   fixed-point positions (chunk_mesh.h)
//   V x u32                     octahedral normals
//   V x u8                      copy ids
//   V x u8                      border masks
//   T x (u32, u32, u32)         indices
// The hash is XXH3-64 of these bytes: equal chunks have equal hashes on every machine,
// and a changed world or generator changes them. Triangles are in face order and the
// mesh in canonical order (chunk_mesh.h CanonicalizeOrder: vertices by first use, each
// triangle smallest index first), so the encoding is a function of the chunk.
//
// Thread safety: pure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/chunk/chunk_mesh.h"

namespace cave {

std::string EncodeChunk(const ChunkMesh& mesh, uint32_t generator_version);

// Parses an encoding; std::nullopt with *error for anything malformed (bad magic, sizes
// that do not add up, counts above `max_triangles`, indices out of range). Input is
// untrusted.
std::optional<ChunkMesh> DecodeChunk(const std::string& bytes, uint32_t* generator_version,
                                     std::string* error, uint64_t max_triangles = 1u << 22);

uint64_t HashBytes(const std::string& bytes);
inline uint64_t ChunkHash(const ChunkMesh& mesh, uint32_t generator_version) {
  return HashBytes(EncodeChunk(mesh, generator_version));
}

}  // namespace cave
