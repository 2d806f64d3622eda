// The checks every streaming client applies to a received chunk (fetch, load, record
// and replay): its hash is HashBytes of its mesh bytes, the bytes decode
// (DecodeChunk) to the announced key, the world's chunk size and generator version, and
// the `empty` flag matches the mesh. Whether the key belongs to the request is the
// caller's check (it knows the request's chunk set).
//
// Thread safety: pure function.
#pragma once

#include <string>

#include "common/chunk/chunk_mesh.h"
#include "common/protocol/messages.h"

namespace cave {

// What is wrong with `chunk` for a server announcing `world`: "" if nothing, else a
// reason naming the chunk. `kind` (if non-null) gets a short tag for counting:
// "hash", "decode" or "header" ("" if fine). `decoded` (if non-null) receives the
// decoded mesh when the chunk passes, so a caller that keeps it does not decode twice.
std::string CheckChunk(const protocol::ChunkData& chunk, const protocol::WorldInfo& world,
                       std::string* kind = nullptr, ChunkMesh* decoded = nullptr);

}  // namespace cave
