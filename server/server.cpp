#include "server/server.h"

#include <cassert>
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

#include <unistd.h>

#include <spdlog/spdlog.h>
#include <asio/strand.hpp>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_generator.h"
#include "common/protocol/world_info.h"
#include "server/metrics.h"

namespace cave {
namespace {

// How often the drain checks whether every session has finished, and how long aborted
// sessions get to close their sockets before the I/O threads stop.
constexpr auto kDrainPoll = std::chrono::milliseconds(20);
constexpr auto kAbortGrace = std::chrono::milliseconds(50);
// Pause before accepting again after an accept error (e.g. EMFILE): retrying at once
// would spin.
constexpr auto kAcceptRetry = std::chrono::milliseconds(100);

}  // namespace

protocol::WorldInfo WorldInfoOf(const World& world, const ServerConfig& config) {
  protocol::WorldInfo info = protocol::DescribeWorld(world);
  info.limits = LimitsOf(config);
  info.encodings = {MeshEncoding::kMeshopt, MeshEncoding::kRaw};
  return info;
}

CachedChunk Server::MakeEntry(const CacheKey& key) {
  // The chunk in another encoding is cheaper to convert than to generate again.
  std::optional<std::string> canonical;
  CachedChunk out;
  out.encoding = key.encoding;
  for (MeshEncoding other : info_.encodings) {
    if (other == key.encoding) continue;
    if (auto c = cache_.Peek({key.chunk, other, key.coarser_mask})) {
      Expected<std::string> decoded = DecodeMesh(c->bytes, c->encoding);
      assert(decoded);  // our own bytes
      canonical = *std::move(decoded);
      out.hash = c->hash;
      out.empty = c->empty;
      out.triangles = c->triangles;
      break;
    }
  }
  std::optional<ChunkStats> generated;
  if (!canonical) {
    GeneratedChunk g = GenerateChunk(field_, key.chunk, key.coarser_mask);
    out.hash = g.hash;
    out.empty = g.mesh.empty();
    out.triangles = g.mesh.triangles.size();
    canonical = std::move(g.bytes);
    generated = g.stats;
  }
  const auto start = std::chrono::steady_clock::now();
  out.bytes = key.encoding == MeshEncoding::kRaw ? std::move(*canonical)
                                                 : EncodeMesh(*canonical, key.encoding);
  const std::chrono::duration<double> encode = std::chrono::steady_clock::now() - start;
  if (generated) stats_.ObserveGeneration(*generated, encode.count(), out.bytes.size());
  return out;
}

Server::Server(const ServerConfig& config, const World& world)
    : config_(config),
      field_(world),
      info_(WorldInfoOf(world, config)),
      cache_(config.cache_mb << 20, [this](const CacheKey& key) { return MakeEntry(key); }),
      scheduler_(&cache_, static_cast<int>(WorkerThreads(config))),
      registry_(config.max_connections, &stats_),
      strand_(asio::make_strand(io_)),
      acceptor_(strand_),
      signals_(strand_, SIGINT, SIGTERM),
      drain_timer_(strand_),
      accept_timer_(strand_),
      heartbeat_timer_(strand_) {
  context_.config = &config_;
  context_.world = &info_;
  context_.source = &scheduler_;
  context_.stats = &stats_;
  context_.registry = &registry_;
}

Server::~Server() {
  scheduler_.Stop();
}

Status Server::Listen() {
  std::error_code ec;
  const asio::ip::address address = asio::ip::make_address(config_.host, ec);
  if (ec) {
    return Unexpected("bad host '" + config_.host + "': " + ec.message());
  }
  const asio::ip::tcp::endpoint endpoint(address, static_cast<uint16_t>(config_.port));
  const std::string where = config_.host + ":" + std::to_string(config_.port);
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    return Unexpected("cannot listen on " + where + ": " + ec.message());
  }
  // Ready from here: the world is built, the cache and workers exist, and connections
  // wait in the listen backlog until Run accepts them a moment later.
  listening_ = true;
  return OkStatus();
}

uint16_t Server::port() const {
  std::error_code ec;
  return acceptor_.local_endpoint(ec).port();
}

std::string Server::Run() {
  signals_.async_wait([this](const std::error_code& ec, int signo) {
    if (ec) return;
    spdlog::info("signal {}: shutting down", signo);
    BeginShutdown();
  });
  Accept();
  Beat();
  spdlog::info("serving '{}' with {} workers, {} I/O threads, cache {} MiB", info_.world_name,
               WorkerThreads(config_), config_.io_threads, config_.cache_mb);
  std::vector<std::thread> threads;
  for (uint32_t i = 1; i < config_.io_threads; ++i) threads.emplace_back([this] { io_.run(); });
  io_.run();
  for (std::thread& t : threads) t.join();
  scheduler_.Stop();
  spdlog::info("stopped");
  return stats_.Json(cache_.counters());
}

std::string Server::MetricsText() const {
  MetricsView view;
  view.stats = &stats_;
  view.world = &info_;
  view.cache = cache_.counters();
  view.open_connections = registry_.live();
  view.jobs_queued = scheduler_.queued();
  view.jobs_running = scheduler_.running();
  view.draining = draining_;
  return RenderMetrics(view);
}

std::string Server::NotReady() const {
  if (draining_) return "draining";
  if (!listening_) return "starting";
  return "";
}

std::string Server::NotAlive() const {
  const int64_t last = heartbeat_.load();
  if (last == 0) return "";
  const auto age =
      std::chrono::steady_clock::now().time_since_epoch() - std::chrono::nanoseconds(last);
  if (age <= kHeartbeatStale) return "";
  return "the I/O threads missed their heartbeat for " +
         std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(age).count()) + " ms";
}

void Server::Beat() {
  heartbeat_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::steady_clock::now().time_since_epoch())
                   .count();
  heartbeat_timer_.expires_after(kHeartbeat);
  heartbeat_timer_.async_wait([this](const std::error_code& ec) {
    if (!ec) Beat();
  });
}

void Server::Accept() {
  acceptor_.async_accept(
      asio::make_strand(io_), [this](const std::error_code& ec, asio::ip::tcp::socket socket) {
        if (shutting_down_ || !acceptor_.is_open()) return;
        if (ec) {
          spdlog::warn("accept failed: {}", ec.message());
          accept_timer_.expires_after(kAcceptRetry);
          accept_timer_.async_wait([this](const std::error_code& wait_ec) {
            if (!wait_ec) Accept();
          });
          return;
        }
        auto session = std::make_shared<Session>(std::move(socket), registry_.NextId(), context_);
        session->Start(registry_.Admit(session));
        Accept();
      });
}

bool Server::OpenWebSocket(int fd) {
  if (draining_.load()) return false;
  asio::ip::tcp::socket socket(asio::make_strand(io_));
  std::error_code ec;
  socket.assign(asio::ip::tcp::v4(), fd, ec);
  if (ec) {
    spdlog::warn("websocket: cannot adopt the socket: {}", ec.message());
    ::close(fd);
    return true;  // fd is gone either way
  }
  auto session = std::make_shared<Session>(std::move(socket), registry_.NextId(), context_,
                                           Transport::kWebSocket);
  session->Start(registry_.Admit(session));
  // A shutdown that began meanwhile may have missed it in ShutdownAll.
  if (draining_.load()) session->BeginShutdown();
  return true;
}

void Server::BeginShutdown() {
  if (shutting_down_) return;
  shutting_down_ = true;
  // First of all: /readyz answers 503 from now on, while the HTTP listener stays open
  // until the drain is over, so that balancers and probes see the replica leave.
  draining_ = true;
  std::error_code ignored;
  acceptor_.close(ignored);
  accept_timer_.cancel();
  registry_.ShutdownAll();
  // A second signal stops at once.
  signals_.async_wait([this](const std::error_code& ec, int) {
    if (!ec) io_.stop();
  });
  Drain(std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.drain_timeout_ms));
}

void Server::Drain(std::chrono::steady_clock::time_point deadline) {
  const size_t live = registry_.live();
  if (live == 0) {
    signals_.cancel();
    io_.stop();
    return;
  }
  if (std::chrono::steady_clock::now() >= deadline) {
    spdlog::warn("drain timeout: closing {} sessions", live);
    registry_.AbortAll();
    signals_.cancel();
    drain_timer_.expires_after(kAbortGrace);
    drain_timer_.async_wait([this](const std::error_code&) { io_.stop(); });
    return;
  }
  drain_timer_.expires_after(kDrainPoll);
  drain_timer_.async_wait([this, deadline](const std::error_code& ec) {
    if (!ec) Drain(deadline);
  });
}

}  // namespace cave
