// The server's counters and histograms: printed as one `stats {JSON}` line on shutdown
// (the contract the integration tests read) and exported by GET /metrics (metrics.h),
// kept cheap enough to bump on every chunk.
//
// Label sets are bounded by construction: every labelled counter is an array indexed by
// a closed enum (message kind, bad-frame reason, wire encoding, error code, generation
// phase); nothing is keyed by a chunk or a client.
//
// Thread safety: every counter is atomic (relaxed: they are statistics, not
// synchronisation) and every histogram lock-free (histogram.h); Json() may run while
// others count.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "common/chunk/chunk_generator.h"
#include "common/protocol/messages.h"
#include "server/histogram.h"

namespace cave {

struct CacheCounters;

// Client messages by kind: the alternatives of protocol::ClientMessage, in its order.
enum class MessageKind { kHello, kRegion, kCancel, kPing };
inline constexpr size_t kMessageKinds = 4;
const char* MessageKindName(MessageKind kind);  // "hello", "region", "cancel", "ping"

// Why a frame was rejected below the message level (session.h, Reading).
enum class BadFrameReason {
  kBadLength,
  kZeroLength,
  kTooLarge,
  kTruncated,
  kUnparsable,
  kBadHeader
};
inline constexpr size_t kBadFrameReasons = 6;
// "bad_length", "zero_length", "too_large", "truncated" (the stream ended inside a
// frame), "unparsable" (not a ClientMessage), "bad_header" (a WebSocket frame the
// protocol refuses: text, fragmented, unmasked, ...).
const char* BadFrameReasonName(BadFrameReason reason);

// The timed phases of GenerateChunk (ChunkStats::wall); kOther is its canonical encoding
// and hash.
enum class GenerationPhase { kClassify, kCleanup, kOctree, kMesh, kSmooth, kOther };
inline constexpr size_t kGenerationPhases = 6;
// "classify", "cleanup", "octree", "mesh", "smooth", "other".
const char* GenerationPhaseName(GenerationPhase phase);

struct ServerStats {
  ServerStats();

  std::atomic<uint64_t> connections_accepted{0};  // admitted sessions
  std::atomic<uint64_t> connections_rejected{0};  // turned away with SERVER_FULL
  std::atomic<uint64_t> requests{0};              // RegionRequests accepted
  std::atomic<uint64_t> chunks_sent{0};
  std::atomic<uint64_t> chunks_skipped{0};  // held by the client with the current hash
  std::atomic<uint64_t> bytes_sent{0};      // written to sockets, framing included
  // Errors sent, by ErrorCode value (every code protocol.proto defines fits).
  std::array<std::atomic<uint64_t>, 16> errors{};
  // Client messages received (parsed), by MessageKind.
  std::array<std::atomic<uint64_t>, kMessageKinds> messages{};
  // Frames rejected, by BadFrameReason.
  std::array<std::atomic<uint64_t>, kBadFrameReasons> bad_frames{};

  // From accepting a RegionRequest to its RegionComplete, for requests that completed
  // (not cancelled).
  Histogram region_latency;
  // From accepting a RegionRequest to its first ChunkData.
  Histogram first_chunk_latency;
  // GenerateChunk's seconds per phase, by GenerationPhase.
  std::array<std::unique_ptr<Histogram>, kGenerationPhases> generation;
  // EncodeChunk's seconds per chunk.
  Histogram encode_seconds;
  // Encoded bytes per triangle of each generated chunk with triangles.
  Histogram bytes_per_triangle;

  // Chunks sent, their mesh bytes (framing excluded) and triangles, by MeshEncoding value.
  std::array<std::atomic<uint64_t>, 3> chunks_by_encoding{}, mesh_bytes{}, triangles{};

  void CountError(protocol::ErrorCode code);
  void CountMessage(const protocol::ClientMessage& message);
  void CountBadFrame(BadFrameReason reason);
  // A chunk queued for a client in `encoding` with `bytes` of mesh and `triangles` (also
  // chunks_sent).
  void CountChunk(MeshEncoding encoding, uint64_t bytes, uint64_t triangles);
  // One generated chunk: its phases, the encoder's time and the encoding's size.
  void ObserveGeneration(const ChunkStats& stats, double encode_seconds, uint64_t encoded_bytes);

  // {"connections_accepted": N, ..., "chunks_generated", "cache_hits",
  //  "single_flight_joins" (from `cache`), ..., "errors": {"bad_frame": N, ...},
  //  "region_latency_seconds": {"count": N, "sum": S},
  //  "time_to_first_chunk_seconds": {"count": N, "sum": S}, "wire": {"meshopt":
  //  {"chunks", "mesh_bytes", "triangles", "bytes_per_triangle"}, ...}}; errors lists
  // only codes that occurred, by ErrorCodeName; wire only the encodings used.
  std::string Json(const CacheCounters& cache) const;
};

}  // namespace cave
