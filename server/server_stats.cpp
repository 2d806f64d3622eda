#include "server/server_stats.h"

#include <nlohmann/json.hpp>

#include "server/chunk_cache.h"

namespace cave {

void ServerStats::CountError(protocol::ErrorCode code) {
  const size_t i = static_cast<size_t>(code);
  if (i < errors.size()) errors[i].fetch_add(1, std::memory_order_relaxed);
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
  return j.dump();
}

}  // namespace cave
