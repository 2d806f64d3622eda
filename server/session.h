// One client connection: the socket, framing, deadlines and the write queue around a
// RequestHandler. Everything of a session runs on its strand (the socket's executor).
//
// Both transports are this class; they differ only in framing (Transport):
//  - kTcp: protobuf's delimited framing (proto/frame_codec.h);
//  - kWebSocket: one binary WebSocket frame per message (websocket_codec.h), on a socket
//    whose upgrade the HTTP listener completed (websocket_endpoint.h). Its own framing
//    errors (text, fragmented, unmasked or unknown frames) are BAD_FRAME; a close frame
//    from the client drops the handler's work and is answered with a close frame; pings
//    and pongs are ignored; every closing below sends a close frame (1000) after the
//    last message.
//
// Reading: async reads into a fixed buffer feed the decoder, capped at max_frame_bytes.
// A bad length prefix or a zero-length frame is BAD_FRAME, a length above the cap
// FRAME_TOO_LARGE as soon as the length is read, before any payload is buffered (both
// fatal: the stream cannot be resynchronised); a frame that is not a ClientMessage is
// BAD_MESSAGE (not fatal). While the write queue holds max_send_queue_bytes or more,
// the session stops reading: a client that sends without reading cannot make the server
// queue answers without bound.
//
// Deadlines are on whole frames: bytes arriving never extend them.
//  - handshake: from accept to a complete Hello, handshake_timeout_ms;
//  - a frame, once its first byte arrived, must complete within idle_timeout_ms;
//  - with nothing owed to the client (no open requests, nothing queued), the next
//    frame must complete within idle_timeout_ms of the last frame or write;
//  - a queued write must make progress within idle_timeout_ms, else the connection is
//    closed without a word (the client is not reading, so it could not be told).
// The first three answer TIMEOUT (fatal).
//
// Writing: serialized frames wait in a queue (bytes counted for the handler's flow
// control) and go out in batches, as gather writes. A chunk frame is a small head
// (SerializeChunkFrameHead) plus the mesh buffer shared with the cache: the mesh is
// never copied between the cache and the socket. Closing is graceful: after the last message (a
// fatal Error or the end of a drain) the queue is flushed, the sending side shut down, and the
// socket closed when the client closes or after close_timeout_ms; input meanwhile is
// read and discarded, so that the kernel does not reset the connection and lose the
// final message. A client that half-closes (EOF) still gets its open requests answered.
//
// Thread safety: Start, BeginShutdown and Abort may be called from any thread (they post
// to the strand); the rest is private to the strand.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <asio/ip/tcp.hpp>
#include <asio/steady_timer.hpp>

#include "common/protocol/messages.h"
#include "proto/frame_codec.h"
#include "server/chunk_job.h"
#include "server/request_handler.h"
#include "server/server_config.h"
#include "server/server_stats.h"
#include "server/session_registry.h"
#include "server/websocket_codec.h"

namespace cave {

// What every session shares; owned by the server, which outlives its sessions.
struct SessionContext {
  const ServerConfig* config = nullptr;
  const protocol::WorldInfo* world = nullptr;
  ChunkSource* source = nullptr;
  ServerStats* stats = nullptr;
  SessionRegistry* registry = nullptr;
};

// How a session frames its messages (see the top of this file).
enum class Transport { kTcp, kWebSocket };

class Session : public std::enable_shared_from_this<Session>,
                public RegisteredSession,
                private HandlerOutput {
 public:
  // `socket` must have been accepted with a strand as its executor; for kWebSocket its
  // upgrade must be complete (the client's next bytes are frames).
  Session(asio::ip::tcp::socket socket, uint64_t id, const SessionContext& context,
          Transport transport = Transport::kTcp);
  ~Session() override;

  // Starts serving; with `admitted` false it answers SERVER_FULL and closes instead.
  void Start(bool admitted);
  // The server is stopping: Goodbye, finish the chunks in flight, close.
  void BeginShutdown() override;
  // Closes the socket now (end of the server's drain).
  void Abort() override;

  uint64_t id() const override { return id_; }

 private:
  using Clock = std::chrono::steady_clock;

  // HandlerOutput.
  void Send(protocol::ServerMessage message) override;
  uint64_t QueuedBytes() const override { return queued_bytes_; }
  void Close() override;

  // Runs a closure the handler posted (a chunk job's result) unless the socket is
  // closed, then checks whether the connection is done.
  void RunHandlerTask(const std::function<void()>& fn);
  void Read();
  void OnRead(const std::error_code& ec, size_t n);
  void Decode();
  // The next frame from the transport's decoder, in WebSocketDecoder's terms (a TCP
  // length prefix that is not a varint is kBadFrame); *why for kBadFrame, *announced for
  // kTooLarge.
  WebSocketDecoder::Status NextFrame(std::string* payload, std::string* why, uint64_t* announced);
  // A WebSocket close frame from the client: drop the work, answer it, close.
  void OnPeerClose();
  // Bytes of a partial frame the decoder holds.
  size_t Buffered() const;
  void Write();
  void OnWrite(const std::error_code& ec, size_t n, size_t frames);
  void ArmTimer(Clock::time_point when);
  void OnTimer();
  // The socket is done: close it and tell the handler and the registry.
  void CloseSocket();
  // After EOF from the client, a write, or a handler task: close the socket if nothing
  // is left to do (closing: flushed and the client closed; else the client closed, the
  // queue is flushed and the handler owes nothing).
  void MaybeFinish();

  asio::ip::tcp::socket socket_;
  const asio::any_io_executor strand_;
  asio::steady_timer timer_;
  const uint64_t id_;
  const SessionContext context_;
  const Transport transport_;
  std::unique_ptr<RequestHandler> handler_;
  FrameDecoder decoder_;         // kTcp
  WebSocketDecoder ws_decoder_;  // kWebSocket

  std::array<char, 16 * 1024> read_buffer_;
  bool reading_ = false;   // a read is outstanding
  bool peer_eof_ = false;  // the client shut down its sending side
  // A queued frame: `head`, then `body` (a chunk's cached mesh; may be null).
  struct Frame {
    std::string head;
    std::shared_ptr<const std::string> body;
    size_t size() const { return head.size() + (body ? body->size() : 0); }
  };
  std::deque<Frame> queue_;
  uint64_t queued_bytes_ = 0;
  bool writing_ = false;
  bool closing_ = false;    // Close() was called: flush, then shut down
  bool send_shut_ = false;  // our sending side is shut down
  bool closed_ = false;     // the socket is closed

  Clock::time_point accepted_, last_frame_;
  Clock::time_point last_write_;  // last write completion, or the start of a fresh write
  Clock::time_point armed_for_;   // the timer's current expiry
  std::optional<Clock::time_point> frame_start_;  // a partial frame is buffered
  uint64_t bytes_in_ = 0, bytes_out_ = 0;         // for the closing log line
};

}  // namespace cave
