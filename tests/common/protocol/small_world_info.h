// The small world the socket-free protocol tests share (request handler, receiver,
// fetch checks, the request fuzzer): 16 m chunks (0.5 m voxels, 32 per chunk) in
// [-64, 64]^3 m, 8 chunks per axis, whose reach (the bounds grown by their largest
// extent, region_chunks.h) is [-192, 192]^3 m; both mesh encodings, as a server offers
// them. Callers set what their test is about (name, seed, limits, generator version).
#pragma once

#include "common/chunk/chunk_codec.h"
#include "common/protocol/messages.h"

namespace cave::test {

inline protocol::WorldInfo SmallWorldInfo() {
  protocol::WorldInfo w;
  w.voxel_size = 0.5;
  w.chunk_size = 32;
  w.bounds_min = glm::dvec3(-64);
  w.bounds_max = glm::dvec3(64);
  w.encodings = {MeshEncoding::kMeshopt, MeshEncoding::kRaw};
  return w;
}

}  // namespace cave::test
