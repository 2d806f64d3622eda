// The protocol state machine of one connection. It never sees a socket: the session
// feeds it decoded ClientMessages (and what went wrong below the message level), and it
// answers with ServerMessages through a HandlerOutput; chunks come from a ChunkSource.
// Both are interfaces, so tests and the fuzz target drive it with fakes.
//
// Rules (protocol.proto is the reference; codes are protocol::ErrorCode):
//  - Hello first: anything else before it is NOT_HANDSHAKEN (fatal); a protocol version
//    other than 1 is PROTOCOL_VERSION (fatal); a second Hello is ALREADY_HANDSHAKEN.
//    The answer to Hello is WorldInfo. The connection's chunks go out in the first
//    encoding of the Hello's list that WorldInfo offers, else raw.
//  - Hello's client name is at most kMaxClientNameBytes (BAD_MESSAGE, fatal); before
//    the handshake an unparsable frame is BAD_MESSAGE and fatal too.
//  - RegionRequest: the id must be > 0 and not open (DUPLICATE_REQUEST); at most
//    max_requests_in_flight open (TOO_MANY_REQUESTS); the region, focus, held list and
//    chunk count as common/protocol/region_chunks.h decides (BAD_REGION,
//    TOO_MANY_CHUNKS; regions past the world's edge are clipped).
//  - Every Error carries its scope (protocol::ScopeOf): a request-scoped error ends that
//    request (or refuses it) and no RegionComplete follows; DUPLICATE_REQUEST,
//    UNKNOWN_REQUEST, ALREADY_HANDSHAKEN and BAD_MESSAGE after the handshake reject one
//    message and leave open requests alone.
//  - An accepted request's chunks (common/chunk/region.h; with levels of detail a cover,
//    each chunk with its coarser mask) are sent strictly nearest-first to the focus
//    (default: the region's centre), then RegionComplete. A chunk the client holds with
//    the same key (level included), coarser mask and the current hash is not sent but
//    counted in chunks_skipped (its hash is known only once the chunk is in the cache,
//    so it may be generated first).
//  - Cancel: the request's queued work is dropped and RegionComplete{cancelled} sent; a
//    Cancel of an id that is not open is UNKNOWN_REQUEST (not fatal).
//  - Ping: Pong with the same nonce.
//  - Flow control: at most max_chunks_in_flight chunks per connection are submitted
//    and not yet sent (more wait in their request); while the output holds
//    max_send_queue_bytes or more, nothing is sent or submitted, so a slow reader
//    slows only itself and its memory stays bounded. Call OnSendProgress when the
//    output's queue shrinks.
//  - Shutdown: Goodbye, no new work (new requests get SHUTTING_DOWN), the chunks in
//    flight are still sent, then RegionComplete{cancelled} for what is left and Close.
//
// Threading: not thread-safe. Every method, and every closure it passes to `post`, must
// run on one thread or strand. ChunkJob callbacks may run on any thread: they only call
// `post`.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "common/chunk/chunk_key.h"
#include "common/chunk/lod_cover.h"
#include "common/protocol/messages.h"
#include "server/chunk_job.h"
#include "server/server_config.h"
#include "server/server_stats.h"

namespace cave {

// The handler's view of its connection.
class HandlerOutput {
 public:
  virtual ~HandlerOutput() = default;
  // Queues a message for the client.
  virtual void Send(protocol::ServerMessage message) = 0;
  // Bytes queued and not yet written.
  virtual uint64_t QueuedBytes() const = 0;
  // Closes the connection once the queue is flushed (bounded by the session). The
  // handler sends nothing after it.
  virtual void Close() = 0;
};

// Runs a closure later on the handler's thread or strand; callable from any thread, and
// still safe (doing nothing) once the connection is gone, since chunk callbacks may
// outlive it.
using Poster = std::function<void(std::function<void()>)>;

class RequestHandler {
 public:
  // Hello.client_name is for logs: protocol.proto allows 64 bytes.
  static constexpr size_t kMaxClientNameBytes = 64;

  // `world` is sent as the answer to Hello (its limits should be LimitsOf(config)).
  // `source`, `output` and `stats` (may be null) must outlive the handler.
  RequestHandler(const ServerConfig& config, protocol::WorldInfo world, uint64_t connection,
                 ChunkSource* source, HandlerOutput* output, Poster post, ServerStats* stats);
  // OnClosed().
  ~RequestHandler();

  RequestHandler(const RequestHandler&) = delete;
  RequestHandler& operator=(const RequestHandler&) = delete;

  void OnMessage(const protocol::ClientMessage& message);
  // A frame that is not a ClientMessage: BAD_MESSAGE, not fatal.
  void OnBadMessage(const std::string& why);
  // A fatal condition found below the message level (BAD_FRAME, FRAME_TOO_LARGE,
  // TIMEOUT, SERVER_FULL): sends the error with fatal = true, drops all work, closes.
  void OnFatal(protocol::ErrorCode code, const std::string& why);
  // The output's queue shrank: send and submit what the flow control held back.
  void OnSendProgress();
  // The server is stopping (see Shutdown above).
  void BeginShutdown();
  // The connection is gone: drop all work. Idempotent.
  void OnClosed();

  bool handshaken() const { return handshaken_; }
  // Close() was called or the connection is gone: the handler ignores all input.
  bool closed() const { return closed_; }
  // The server owes the client something: open requests or chunks in flight.
  bool busy() const { return !requests_.empty() || in_flight_ > 0; }

  // What this connection got, for its closing log line.
  struct Totals {
    uint64_t requests = 0;  // RegionRequests accepted
    uint64_t chunks_sent = 0, chunks_skipped = 0;
    uint64_t errors = 0;  // Error messages sent
  };
  const Totals& totals() const { return totals_; }

 private:
  struct Request {
    uint64_t serial = 0;             // tells a reused id's callbacks from the old ones
    std::vector<CoverChunk> chunks;  // nearest first
    glm::dvec3 focus{0.0};
    std::map<std::pair<ChunkKey, uint32_t>, uint64_t> held;  // (key, coarser mask) -> hash
    size_t submitted = 0;                                    // chunks[0, submitted) were submitted
    size_t finished = 0;  // chunks[0, finished) were sent or skipped
    std::map<size_t, std::shared_ptr<const CachedChunk>> ready;  // arrived, not yet sent
    uint32_t sent = 0, skipped = 0;
    CancelFlag cancelled;
    std::chrono::steady_clock::time_point accepted;  // for the latency histograms
  };
  using Requests = std::map<uint32_t, Request>;

  void OnHello(const protocol::Hello& hello);
  void OnRegion(const protocol::RegionRequest& request);
  void OnCancel(const protocol::Cancel& cancel);
  void OnChunk(uint32_t id, uint64_t serial, size_t index,
               std::shared_ptr<const CachedChunk> chunk);
  // Sends ready chunks in order, completes finished requests, submits more work.
  void Pump();
  // Sends the request's ready chunks in order; completes (and erases) it when all are.
  void Flush(Requests::iterator it);
  void Submit(uint32_t id, Request* request);
  // Sends RegionComplete and forgets the request; its outstanding jobs become orphans.
  void Finish(Requests::iterator it, bool cancelled);
  // Forgets the request without a word; its outstanding jobs become orphans.
  void Drop(Requests::iterator it);
  void DropAll();
  void SendError(uint32_t request_id, protocol::ErrorCode code, const std::string& message,
                 bool fatal);
  bool Congested() const;
  bool CanSubmit() const;
  void CloseOutput();

  const ServerConfig config_;
  const protocol::WorldInfo world_;
  const uint64_t connection_;
  ChunkSource* source_;
  HandlerOutput* output_;
  const Poster post_;
  ServerStats* stats_;

  bool handshaken_ = false;
  MeshEncoding encoding_ = MeshEncoding::kRaw;  // chosen at Hello
  bool draining_ = false;
  bool closed_ = false;
  Requests requests_;
  uint64_t next_serial_ = 1;
  // Chunks submitted and not yet sent or skipped, including those of finished requests
  // whose jobs have not come back yet (they still hold a place in the scheduler).
  size_t in_flight_ = 0;
  uint32_t next_turn_ = 0;  // submission resumes at the first request id >= this
  Totals totals_;
};

}  // namespace cave
