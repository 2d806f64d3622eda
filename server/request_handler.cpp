#include "server/request_handler.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/chunk/region.h"
#include "common/protocol/region_chunks.h"
#include "server/structured_log.h"

namespace cave {
namespace {

namespace p = protocol;

// Client text in logs: bounded and printable.
std::string Printable(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 64)) out.push_back(c >= 0x20 && c < 0x7f ? c : '?');
  return out;
}

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

RequestHandler::RequestHandler(const ServerConfig& config, p::WorldInfo world, uint64_t connection,
                               ChunkSource* source, HandlerOutput* output, Poster post,
                               ServerStats* stats)
    : config_(config),
      world_(std::move(world)),
      connection_(connection),
      source_(source),
      output_(output),
      post_(std::move(post)),
      stats_(stats) {}

RequestHandler::~RequestHandler() {
  OnClosed();
}

void RequestHandler::OnMessage(const p::ClientMessage& message) {
  if (closed_) return;
  if (stats_) stats_->CountMessage(message);
  if (const auto* hello = std::get_if<p::Hello>(&message)) {
    OnHello(*hello);
    return;
  }
  if (!handshaken_) {
    OnFatal(p::ErrorCode::kNotHandshaken, "the first message must be Hello");
    return;
  }
  if (const auto* region = std::get_if<p::RegionRequest>(&message)) {
    OnRegion(*region);
  } else if (const auto* cancel = std::get_if<p::Cancel>(&message)) {
    OnCancel(*cancel);
  } else if (const auto* ping = std::get_if<p::Ping>(&message)) {
    output_->Send(p::Pong{ping->nonce});
  }
}

void RequestHandler::OnHello(const p::Hello& hello) {
  if (handshaken_) {
    SendError(0, p::ErrorCode::kAlreadyHandshaken, "Hello was already received", false);
    return;
  }
  if (hello.protocol_version != p::kProtocolVersion) {
    OnFatal(p::ErrorCode::kBadProtocolVersion,
            "protocol version " + std::to_string(hello.protocol_version) +
                " is not supported; this server speaks " + std::to_string(p::kProtocolVersion));
    return;
  }
  if (hello.client_name.size() > kMaxClientNameBytes) {
    OnFatal(p::ErrorCode::kBadMessage,
            "the client name has " + std::to_string(hello.client_name.size()) +
                " bytes; the limit is " + std::to_string(kMaxClientNameBytes));
    return;
  }
  handshaken_ = true;
  for (MeshEncoding e : hello.encodings) {
    if (std::find(world_.encodings.begin(), world_.encodings.end(), e) != world_.encodings.end()) {
      encoding_ = e;
      break;
    }
  }
  spdlog::debug("connection {}: hello from '{}', chunks in {}", connection_,
                Printable(hello.client_name), MeshEncodingName(encoding_));
  output_->Send(world_);
}

void RequestHandler::OnRegion(const p::RegionRequest& request) {
  const uint32_t id = request.request_id;
  if (draining_) {
    SendError(id, p::ErrorCode::kShuttingDown, "the server is shutting down", false);
    return;
  }
  if (id == 0 || requests_.count(id) != 0) {
    SendError(id, p::ErrorCode::kDuplicateRequest,
              id == 0 ? "request id 0 is reserved" : "request id is already open", false);
    return;
  }
  if (requests_.size() >= config_.max_requests_in_flight) {
    SendError(id, p::ErrorCode::kTooManyRequests,
              "at most " + std::to_string(config_.max_requests_in_flight) +
                  " requests may be open at once",
              false);
    return;
  }
  protocol::RegionChunks chunks = ChunksOfRequest(request, world_, config_.max_chunks_per_request);
  if (!chunks.ok()) {
    SendError(id, chunks.error, chunks.message, false);
    return;
  }
  Request r;
  r.serial = next_serial_++;
  r.focus = chunks.focus;
  r.chunks = std::move(chunks.chunks);
  for (const p::HeldChunk& h : request.held) r.held[{h.key, h.coarser_mask}] = h.hash;
  r.cancelled = std::make_shared<std::atomic<bool>>(false);
  r.accepted = std::chrono::steady_clock::now();
  spdlog::debug("connection {}: request {} for {} chunks ({} held)", connection_, id,
                r.chunks.size(), r.held.size());
  requests_.emplace(id, std::move(r));
  if (stats_) stats_->requests.fetch_add(1, std::memory_order_relaxed);
  ++totals_.requests;
  Pump();
}

void RequestHandler::OnCancel(const p::Cancel& cancel) {
  auto it = requests_.find(cancel.request_id);
  if (it == requests_.end()) {
    SendError(cancel.request_id, p::ErrorCode::kUnknownRequest, "no open request has this id",
              false);
    return;
  }
  Finish(it, /*cancelled=*/true);
  source_->Sweep(connection_);
  Pump();
}

void RequestHandler::OnChunk(uint32_t id, uint64_t serial, size_t index,
                             std::shared_ptr<const CachedChunk> chunk) {
  auto it = requests_.find(id);
  if (it == requests_.end() || it->second.serial != serial) {
    // An orphan: its request was cancelled or finished by shutdown.
    assert(in_flight_ > 0);
    --in_flight_;
  } else if (!chunk) {
    // Skipped although the request is live: the source stopped (server shutdown). The
    // error ends the request: no RegionComplete follows it.
    SendError(id, p::ErrorCode::kInternal, "chunk generation was abandoned", false);
    --in_flight_;
    Drop(it);
  } else {
    it->second.ready.emplace(index, std::move(chunk));
  }
  if (!closed_) Pump();
}

void RequestHandler::Pump() {
  for (auto it = requests_.begin(); it != requests_.end();) {
    auto next = std::next(it);
    Flush(it);
    it = next;
  }
  // Submit round-robin over the requests, one chunk per request per pass, starting after
  // the request that submitted last, until the connection's in-flight cap.
  for (bool any = true; any;) {
    any = false;
    auto it = requests_.lower_bound(next_turn_);
    for (size_t n = requests_.size(); n > 0 && CanSubmit(); --n, ++it) {
      if (it == requests_.end()) it = requests_.begin();
      Request& r = it->second;
      if (r.submitted < r.chunks.size()) {
        Submit(it->first, &r);
        any = true;
      }
    }
  }
  if (draining_ && in_flight_ == 0) {
    while (!requests_.empty()) Finish(requests_.begin(), /*cancelled=*/true);
    CloseOutput();
  }
}

void RequestHandler::Flush(Requests::iterator it) {
  Request& r = it->second;
  for (auto ready = r.ready.find(r.finished); ready != r.ready.end();
       ready = r.ready.find(r.finished)) {
    const CachedChunk& c = *ready->second;
    const CoverChunk& chunk = r.chunks[r.finished];
    const auto held = r.held.find({chunk.key, chunk.coarser_mask});
    if (held != r.held.end() && held->second == c.hash) {
      ++r.skipped;
      if (stats_) stats_->chunks_skipped.fetch_add(1, std::memory_order_relaxed);
      ++totals_.chunks_skipped;
    } else {
      if (Congested()) break;
      // The message shares the cached bytes (an aliasing pointer keeps the entry alive).
      p::SharedBytes mesh(std::shared_ptr<const std::string>(ready->second, &c.bytes));
      output_->Send(p::ChunkData{it->first, chunk.key, c.hash, c.empty, std::move(mesh), c.encoding,
                                 chunk.coarser_mask});
      if (stats_ && r.sent == 0) {
        stats_->first_chunk_latency.Observe(SecondsSince(r.accepted));
      }
      ++r.sent;
      ++totals_.chunks_sent;
      if (stats_) stats_->CountChunk(c.encoding, c.bytes.size(), c.triangles);
    }
    r.ready.erase(ready);
    ++r.finished;
    --in_flight_;
  }
  if (r.finished == r.chunks.size()) Finish(it, /*cancelled=*/false);
}

void RequestHandler::Submit(uint32_t id, Request* r) {
  const size_t index = r->submitted++;
  ++in_flight_;
  next_turn_ = id + 1;
  ChunkJob job;
  job.key = r->chunks[index].key;
  job.coarser_mask = r->chunks[index].coarser_mask;
  job.encoding = encoding_;
  job.priority = SquaredDistanceToChunkCentre(job.key, r->focus, world_.voxel_size,
                                              static_cast<int>(world_.chunk_size));
  job.connection = connection_;
  job.cancelled = r->cancelled;
  job.done = [post = post_, this, id, serial = r->serial,
              index](std::shared_ptr<const CachedChunk> chunk) {
    post([this, id, serial, index, chunk = std::move(chunk)]() mutable {
      OnChunk(id, serial, index, std::move(chunk));
    });
  };
  source_->Submit(std::move(job));
}

void RequestHandler::Finish(Requests::iterator it, bool cancelled) {
  const Request& r = it->second;
  const double seconds = SecondsSince(r.accepted);
  if (stats_ && !cancelled) stats_->region_latency.Observe(seconds);
  if (spdlog::should_log(spdlog::level::debug)) {  // the fields cost allocations
    LogEvent(spdlog::level::debug, "request_done",
             {{"connection", connection_},
              {"request", it->first},
              {"cancelled", cancelled},
              {"seconds", seconds},
              {"chunks", r.chunks.size()},
              {"sent", r.sent},
              {"skipped", r.skipped}});
  }
  output_->Send(p::RegionComplete{it->first, static_cast<uint32_t>(r.chunks.size()), r.sent,
                                  r.skipped, cancelled});
  Drop(it);
}

void RequestHandler::Drop(Requests::iterator it) {
  Request& r = it->second;
  assert(in_flight_ >= r.ready.size());
  in_flight_ -= r.ready.size();
  r.cancelled->store(true, std::memory_order_release);
  requests_.erase(it);
}

void RequestHandler::OnBadMessage(const std::string& why) {
  if (closed_) return;
  if (!handshaken_) {
    OnFatal(p::ErrorCode::kBadMessage, why + "; the first message must be a valid Hello");
    return;
  }
  SendError(0, p::ErrorCode::kBadMessage, why, false);
}

void RequestHandler::OnFatal(p::ErrorCode code, const std::string& why) {
  if (closed_) return;
  SendError(0, code, why, true);
  DropAll();
  CloseOutput();
}

void RequestHandler::OnSendProgress() {
  if (!closed_) Pump();
}

void RequestHandler::BeginShutdown() {
  if (closed_ || draining_) return;
  draining_ = true;
  output_->Send(p::Goodbye{"the server is shutting down"});
  Pump();
}

void RequestHandler::OnClosed() {
  closed_ = true;
  DropAll();
}

void RequestHandler::DropAll() {
  for (auto& [id, r] : requests_) {
    in_flight_ -= r.ready.size();
    r.cancelled->store(true, std::memory_order_release);
  }
  const bool any = !requests_.empty();
  requests_.clear();
  if (any) source_->Sweep(connection_);
}

void RequestHandler::SendError(uint32_t request_id, p::ErrorCode code, const std::string& message,
                               bool fatal) {
  spdlog::debug("connection {}: error {} ({}){}", connection_, p::ErrorCodeName(code), message,
                fatal ? ", closing" : "");
  if (stats_) stats_->CountError(code);
  ++totals_.errors;
  output_->Send(p::Error{request_id, code, message, fatal, p::ScopeOf(code, fatal)});
}

bool RequestHandler::Congested() const {
  return output_->QueuedBytes() >= config_.max_send_queue_bytes;
}

bool RequestHandler::CanSubmit() const {
  return !draining_ && in_flight_ < config_.max_chunks_in_flight && !Congested();
}

void RequestHandler::CloseOutput() {
  closed_ = true;
  output_->Close();
}

}  // namespace cave
