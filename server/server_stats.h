// The server's counters, printed as one `stats {JSON}` line on shutdown (the contract
// the integration tests read) and kept cheap enough to bump on every chunk.
//
// Thread safety: every counter is atomic (relaxed: they are statistics, not
// synchronisation); Json() may run while others count.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "common/protocol/messages.h"

namespace cave {

struct CacheCounters;

struct ServerStats {
  std::atomic<uint64_t> connections_accepted{0};  // admitted sessions
  std::atomic<uint64_t> connections_rejected{0};  // turned away with SERVER_FULL
  std::atomic<uint64_t> requests{0};              // RegionRequests accepted
  std::atomic<uint64_t> chunks_sent{0};
  std::atomic<uint64_t> chunks_skipped{0};  // held by the client with the current hash
  std::atomic<uint64_t> bytes_sent{0};      // written to sockets, framing included
  // Errors sent, by ErrorCode value (every code protocol.proto defines fits).
  std::array<std::atomic<uint64_t>, 16> errors{};

  // Chunks sent, their mesh bytes and triangles, by MeshEncoding value.
  std::array<std::atomic<uint64_t>, 3> chunks_by_encoding{}, mesh_bytes{}, triangles{};

  void CountError(protocol::ErrorCode code);
  // A chunk sent in `encoding` with `bytes` of mesh and `triangles` (also chunks_sent).
  void CountChunk(MeshEncoding encoding, uint64_t bytes, uint64_t triangles);

  // {"connections_accepted": N, ..., "chunks_generated", "cache_hits",
  //  "single_flight_joins" (from `cache`), ..., "errors": {"bad_frame": N, ...}}; errors
  // lists only codes that occurred, by ErrorCodeName; "wire": {"meshopt": {"chunks",
  // "mesh_bytes", "triangles", "bytes_per_triangle"}, ...} for the encodings used.
  std::string Json(const CacheCounters& cache) const;
};

}  // namespace cave
