#include "server/server_stats.h"

#include <algorithm>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/chunk_cache.h"

namespace cave {
namespace {

// Request latencies: a warm region of a few hundred chunks streams in milliseconds, a
// cold one (about 40 ms of one core per chunk) takes seconds to a minute; roughly
// 1-2.5-5 steps from 1 ms to 2 min.
const std::vector<double> kLatencyBounds = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25,
                                            0.5,   1,      2.5,   5,    10,    30,   60,  120};
// Generation phases: a whole chunk takes about 40 ms, its phases from well under a
// millisecond (an empty chunk's mesh) to a few hundred ms (a dense chunk under load).
const std::vector<double> kPhaseBounds = {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01,
                                          0.025,  0.05,    0.1,    0.25,  0.5,    1,     2.5};
// The canonical encoding costs tens of microseconds to a few milliseconds per chunk.
const std::vector<double> kEncodeBounds = {0.00001, 0.000025, 0.00005, 0.0001, 0.00025, 0.0005,
                                           0.001,   0.0025,   0.005,   0.01,   0.025,   0.05};
// Bytes per triangle of the canonical encoding: about 3 vertices' worth of fixed-point
// positions and normals shared between neighbours plus the indices; a compressed
// encoding would land lower.
const std::vector<double> kBytesPerTriangleBounds = {2,  4,  6,  8,  10, 12,  14, 16,
                                                     20, 24, 32, 48, 64, 128, 256};

}  // namespace

const char* MessageKindName(MessageKind kind) {
  static constexpr const char* kNames[] = {"hello", "region", "cancel", "ping"};
  return kNames[static_cast<size_t>(kind)];
}

const char* BadFrameReasonName(BadFrameReason reason) {
  static constexpr const char* kNames[] = {"bad_length", "zero_length", "too_large",
                                           "truncated",  "unparsable",  "bad_header"};
  return kNames[static_cast<size_t>(reason)];
}

const char* GenerationPhaseName(GenerationPhase phase) {
  static constexpr const char* kNames[] = {"classify", "cleanup", "octree",
                                           "mesh",     "smooth",  "other"};
  return kNames[static_cast<size_t>(phase)];
}

ServerStats::ServerStats()
    : region_latency(kLatencyBounds),
      first_chunk_latency(kLatencyBounds),
      encode_seconds(kEncodeBounds),
      bytes_per_triangle(kBytesPerTriangleBounds) {
  for (auto& h : generation) h = std::make_unique<Histogram>(kPhaseBounds);
}

void ServerStats::CountError(protocol::ErrorCode code) {
  const size_t i = static_cast<size_t>(code);
  if (i < errors.size()) errors[i].fetch_add(1, std::memory_order_relaxed);
}

void ServerStats::CountMessage(const protocol::ClientMessage& message) {
  static_assert(std::variant_size_v<protocol::ClientMessage> == kMessageKinds);
  messages[message.index()].fetch_add(1, std::memory_order_relaxed);
}

void ServerStats::CountBadFrame(BadFrameReason reason) {
  bad_frames[static_cast<size_t>(reason)].fetch_add(1, std::memory_order_relaxed);
}

void ServerStats::CountChunk(MeshEncoding encoding, uint64_t bytes, uint64_t tris) {
  chunks_sent.fetch_add(1, std::memory_order_relaxed);
  const size_t i = static_cast<size_t>(encoding);
  if (i >= mesh_bytes.size()) return;
  chunks_by_encoding[i].fetch_add(1, std::memory_order_relaxed);
  mesh_bytes[i].fetch_add(bytes, std::memory_order_relaxed);
  triangles[i].fetch_add(tris, std::memory_order_relaxed);
}

void ServerStats::ObserveGeneration(const ChunkStats& s, double encode, uint64_t encoded_bytes) {
  // Wall seconds: what a client waits for. "other" is the canonical encoding and its hash.
  const double phases[] = {s.wall.classify, s.wall.cleanup, s.wall.octree,
                           s.wall.mesh,     s.wall.smooth,  s.wall.encode};
  for (size_t i = 0; i < kGenerationPhases; ++i) generation[i]->Observe(phases[i]);
  encode_seconds.Observe(encode);
  if (s.triangles > 0) {
    bytes_per_triangle.Observe(static_cast<double>(encoded_bytes) /
                               static_cast<double>(s.triangles));
  }
}

std::string ServerStats::Json(const CacheCounters& cache) const {
  nlohmann::ordered_json j;
  j["connections_accepted"] = connections_accepted.load();
  j["connections_rejected"] = connections_rejected.load();
  j["requests"] = requests.load();
  j["chunks_generated"] = cache.generated;
  j["cache_hits"] = cache.hits;
  j["single_flight_joins"] = cache.joins;
  j["cache_evictions"] = cache.evictions;
  j["cache_bytes"] = cache.bytes;
  j["chunks_sent"] = chunks_sent.load();
  j["chunks_skipped"] = chunks_skipped.load();
  j["bytes_sent"] = bytes_sent.load();
  nlohmann::ordered_json e = nlohmann::ordered_json::object();
  for (size_t i = 0; i < errors.size(); ++i) {
    const uint64_t n = errors[i].load();
    if (n > 0) e[protocol::ErrorCodeName(static_cast<protocol::ErrorCode>(i))] = n;
  }
  j["errors"] = e;
  for (const auto& [name, h] : {std::pair{"region_latency_seconds", &region_latency},
                                std::pair{"time_to_first_chunk_seconds", &first_chunk_latency}}) {
    const HistogramSnapshot s = h->Snapshot();
    j[name] = {{"count", s.count}, {"sum", s.sum}};
  }
  nlohmann::ordered_json wire = nlohmann::ordered_json::object();
  for (size_t i = 0; i < mesh_bytes.size(); ++i) {
    const uint64_t chunks = chunks_by_encoding[i].load(), bytes = mesh_bytes[i].load(),
                   tris = triangles[i].load();
    if (chunks == 0) continue;
    wire[MeshEncodingName(static_cast<MeshEncoding>(i))] = {
        {"chunks", chunks},
        {"mesh_bytes", bytes},
        {"triangles", tris},
        {"bytes_per_triangle",
         tris > 0 ? static_cast<double>(bytes) / static_cast<double>(tris) : 0.0}};
  }
  j["wire"] = wire;
  return j.dump();
}

}  // namespace cave
