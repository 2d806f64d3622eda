// The checks every streaming client applies to a received chunk (fetch, load, record
// and replay): its mesh decodes from its wire encoding to canonical bytes (DecodeMesh,
// common/chunk/chunk_codec.h; raw is already canonical), its hash is HashBytes of those
// bytes, they decode (DecodeChunk) to the announced key, the world's chunk size and
// generator version, and the `empty` flag matches the mesh. This is the one place a
// client decodes wire encodings. Whether the key belongs to the request is the
// caller's check (it knows the request's chunk set).
//
// Thread safety: pure function.
#pragma once

#include <string>

#include "common/base/expected.h"
#include "common/chunk/chunk_mesh.h"
#include "common/protocol/messages.h"

namespace cave {

// Figures of one check, for the clients' statistics.
struct ChunkCheckInfo {
  double decode_seconds = 0;     // wire encoding to canonical bytes (0 for raw)
  uint64_t canonical_bytes = 0;  // after that decoding (0 if it failed)
  uint64_t triangles = 0;        // of the canonical bytes (0 if they do not decode)
};

// Decoding speed for statistics: MB (10^6 bytes) of canonical bytes per second, 0 when
// nothing was decoded.
inline double DecodeRate(uint64_t canonical_bytes, double seconds) {
  return seconds > 0 ? static_cast<double>(canonical_bytes) / seconds / 1e6 : 0.0;
}

// Whether `chunk` is right for a server announcing `world`: OkStatus, or a reason naming
// the chunk. `kind` (if non-null) gets a short tag for counting:
// "hash", "decode" (the wire encoding or the canonical bytes do not decode) or "header"
// ("" if fine). `decoded` (if non-null) receives the decoded mesh when the chunk passes, so a
// caller that keeps it does not decode twice; `info` (if non-null) the figures above.
Status CheckChunk(const protocol::ChunkData& chunk, const protocol::WorldInfo& world,
                  std::string* kind = nullptr, ChunkMesh* decoded = nullptr,
                  ChunkCheckInfo* info = nullptr);

}  // namespace cave
