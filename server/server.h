// cave-server's top level: the acceptor, the I/O threads, the generation pool, the
// cache, and the graceful shutdown on SIGINT and SIGTERM.
//
// Shutdown: stop accepting; every session says Goodbye and finishes its chunks in
// flight (RequestHandler); after drain_timeout_ms the remaining sessions are closed;
// then the workers stop and Run returns the statistics.
//
// Thread safety: construct, Listen and Run from one thread; Run blocks.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/signal_set.hpp>
#include <asio/steady_timer.hpp>

#include "common/base/expected.h"
#include "common/protocol/messages.h"
#include "common/world/world.h"
#include "common/world/world_field.h"
#include "server/chunk_cache.h"
#include "server/scheduler.h"
#include "server/server_config.h"
#include "server/server_stats.h"
#include "server/session.h"
#include "server/session_registry.h"

namespace cave {

// What Hello is answered with: the world's identity, geometry and spawn, and the limits.
protocol::WorldInfo WorldInfoOf(const World& world, const ServerConfig& config);

class Server {
 public:
  // `world` must outlive the server. Starts the generation workers.
  Server(const ServerConfig& config, const World& world);
  ~Server();

  // Binds config.host:config.port (SO_REUSEADDR) and listens. A failure ("bad host ...",
  // "cannot listen on HOST:PORT: ...") for an address that does not parse or cannot be
  // bound.
  Status Listen();
  // The bound port (the real one when config.port is 0); valid after Listen.
  uint16_t port() const;

  // Serves the upgraded WebSocket connection on socket `fd` (websocket_endpoint.h) as a
  // Session with Transport::kWebSocket on a strand of the I/O threads, admitted under
  // max_connections together with the TCP ones (else it answers SERVER_FULL). Takes
  // ownership of fd and returns true; false once the shutdown began (fd is then left to
  // the caller). Any thread.
  bool OpenWebSocket(int fd);

  // Serves until SIGINT or SIGTERM, shuts down gracefully, and returns the statistics
  // as one line of JSON (ServerStats::Json).
  std::string Run();

  // The Prometheus exposition of the live statistics (metrics.h). Any thread.
  std::string MetricsText() const;
  // Empty once Listen succeeded and until the shutdown begins; otherwise why not
  // ("starting", "draining"): what /readyz answers. Any thread.
  std::string NotReady() const;
  // Empty while the I/O threads run handlers (a heartbeat on the I/O context is at most
  // kHeartbeatStale old, or Run has not started yet); otherwise why not: what /healthz
  // answers, so that liveness fails for a wedged event loop, not only a dead process.
  // Any thread.
  std::string NotAlive() const;

  // The heartbeat's period, and the age at which a missed one means "not alive": ten
  // periods survive a loaded node's scheduling hiccups.
  static constexpr std::chrono::milliseconds kHeartbeat{1000};
  static constexpr std::chrono::milliseconds kHeartbeatStale{10000};

 private:
  void Accept();
  void BeginShutdown();
  void Drain(std::chrono::steady_clock::time_point deadline);
  void Beat();
  // The cache's generator (a worker thread): the chunk's wire bytes in key.encoding,
  // decoded from another cached encoding if there is one, else generated; compression
  // runs here, never on an I/O thread.
  CachedChunk MakeEntry(const CacheKey& key);

  const ServerConfig config_;
  const WorldField field_;
  const protocol::WorldInfo info_;
  ServerStats stats_;
  ChunkCache cache_;
  Scheduler scheduler_;
  SessionRegistry registry_;  // outlives io_: sessions remove themselves on destruction
  asio::io_context io_;
  asio::any_io_executor strand_;  // acceptor, signals and drain timer
  asio::ip::tcp::acceptor acceptor_;
  asio::signal_set signals_;
  asio::steady_timer drain_timer_;
  asio::steady_timer accept_timer_;  // retry after a failed accept (e.g. out of descriptors)
  asio::steady_timer heartbeat_timer_;
  SessionContext context_;
  bool shutting_down_ = false;
  // For other threads (the HTTP listener): Listen succeeded; shutdown began.
  std::atomic<bool> listening_{false};
  std::atomic<bool> draining_{false};
  // steady_clock nanoseconds of the last heartbeat; 0 before Run.
  std::atomic<int64_t> heartbeat_{0};
};

}  // namespace cave
