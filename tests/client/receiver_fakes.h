// Fakes for the socket-free client tests (RegionReceiver, LoadRequests): a small
// world and valid chunks for it (empty meshes, which still carry the canonical encoding
// and a true hash).
#pragma once

#include <cstdint>
#include <string>

#include "common/chunk/chunk_encoding.h"
#include "common/chunk/chunk_mesh.h"
#include "common/protocol/messages.h"
#include "tests/common/protocol/small_world_info.h"

namespace cave::test {

namespace p = protocol;

// A world of 16 m chunks (0.5 m voxels, 32 per chunk) spanning [-64, 64] m.
inline p::WorldInfo FakeWorld() {
  p::WorldInfo w = SmallWorldInfo();
  w.generator_version = 2;
  w.limits.max_chunks_per_request = 64;
  return w;
}

// A box meeting chunks (0, 0, 0) and (1, 0, 0).
inline p::RegionRequest TwoChunkBox(uint32_t id) {
  p::RegionRequest r;
  r.request_id = id;
  r.kind = p::RegionRequest::Kind::kBox;
  r.box_min = glm::dvec3(1, 1, 1);
  r.box_max = glm::dvec3(31, 15, 15);
  return r;
}

// A valid (empty) chunk `key` of request `id`.
inline p::ChunkData FakeChunk(const p::WorldInfo& world, uint32_t id, const ChunkKey& key) {
  ChunkMesh mesh;
  mesh.key = key;
  mesh.chunk_size = static_cast<int>(world.chunk_size);
  p::ChunkData c;
  c.request_id = id;
  c.key = key;
  c.mesh = EncodeChunk(mesh, world.generator_version);
  c.hash = HashBytes(c.mesh);
  c.empty = true;
  return c;
}

}  // namespace cave::test
