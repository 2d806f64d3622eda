// What GET /metrics answers: every counter, gauge and histogram of the server in the
// Prometheus text format (prometheus_writer.h), from the live statistics.
//
// Names follow Prometheus's conventions (cave_ prefix, _total for counters, base units
// in the name: _seconds, _bytes); labels come only from closed sets (server_stats.h),
// never from chunk keys or client addresses. cave_build_info is 1 with the build's and
// the world's identity as labels.
//
// Thread safety: RenderMetrics reads atomics and snapshots: call it from any thread,
// while the server runs.
#pragma once

#include <cstddef>
#include <string>

#include "common/protocol/messages.h"
#include "server/chunk_cache.h"
#include "server/server_stats.h"

namespace cave {

struct MetricsView {
  const ServerStats* stats = nullptr;          // never null
  const protocol::WorldInfo* world = nullptr;  // never null
  CacheCounters cache;
  size_t open_connections = 0;
  size_t jobs_queued = 0;
  size_t jobs_running = 0;
  bool draining = false;
};

// The exposition text (every family with HELP and TYPE, also those still at zero, so
// that rate() and dashboards work from the first scrape).
std::string RenderMetrics(const MetricsView& view);

}  // namespace cave
