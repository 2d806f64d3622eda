#include "server/server_stats.h"

#include <nlohmann/json.hpp>

#include "server/chunk_cache.h"

namespace cave {

void ServerStats::CountError(protocol::ErrorCode code) {
  const size_t i = static_cast<size_t>(code);
  if (i < errors.size()) errors[i].fetch_add(1, std::memory_order_relaxed);
}

void ServerStats::CountChunk(MeshEncoding encoding, uint64_t bytes, uint64_t tris) {
  chunks_sent.fetch_add(1, std::memory_order_relaxed);
  const size_t i = static_cast<size_t>(encoding);
  if (i >= mesh_bytes.size()) return;
  chunks_by_encoding[i].fetch_add(1, std::memory_order_relaxed);
  mesh_bytes[i].fetch_add(bytes, std::memory_order_relaxed);
  triangles[i].fetch_add(tris, std::memory_order_relaxed);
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
