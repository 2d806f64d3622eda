// One WebSocket connection (GET /ws on the HTTP listener) around the same
// RequestHandler as a TCP Session: one ClientMessage or ServerMessage per binary
// WebSocket message, no length prefix (protocol.proto, Transport).
//
// The transport is a WebSocketLink (http_listener.cpp adapts civetweb's connection);
// it delivers received frames on its reader thread through OnFrame and sends from this
// session's writer thread. The handler and the deadlines run on a strand of the
// server's I/O context, as for TCP.
//
// Framing (each fatal, like the TCP framing errors, since the peer is broken):
//  - a text, fragmented or continuation frame, or an empty binary one: BAD_FRAME;
//  - a binary frame over max_frame_bytes: FRAME_TOO_LARGE (the WebSocket library has
//    buffered the frame by then: the cap bounds what the handler parses, and the
//    listener's own limits bound the rest);
//  - a payload that is not a ClientMessage: BAD_MESSAGE (not fatal after the
//    handshake, fatal before it: RequestHandler).
// Ping and pong frames are ignored; a close frame ends the connection.
//
// Flow control as for TCP: while max_send_queue_bytes or more wait to be sent, OnFrame
// blocks the reader (so the library stops reading the socket) and the handler holds
// back. Deadlines on the strand: no Hello within handshake_timeout_ms, or no frame for
// idle_timeout_ms while nothing is owed, answer TIMEOUT (fatal); a send that makes no
// progress for idle_timeout_ms closes the connection without a word. (A frame's bytes
// are assembled by the library, whose own read timeout bounds a frame left half sent.)
//
// Closing: after a fatal Error or the end of a drain the queue is flushed, then the
// link sends a close frame and ends the connection.
//
// Thread safety: OnFrame and OnDisconnected from the link's reader thread (one at a
// time); Start, BeginShutdown and Abort from any thread; the rest runs on the strand
// or the writer thread, sharing the queue under one mutex.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <asio/any_io_executor.hpp>
#include <asio/steady_timer.hpp>

#include "server/request_handler.h"
#include "server/session.h"
#include "server/session_registry.h"

namespace cave {

// The transport under a WebSocket session. Called from the session's writer thread only,
// never after the reader thread's OnDisconnected returned.
class WebSocketLink {
 public:
  virtual ~WebSocketLink() = default;
  // Sends one binary message; blocks until it is written (bounded by the library's
  // write timeout). False if the connection failed.
  virtual bool SendBinary(const std::string& payload) = 0;
  // Sends a close frame and makes the reader end the connection soon.
  virtual void Close() = 0;
};

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession>,
                         public RegisteredSession,
                         private HandlerOutput {
 public:
  // WebSocket frame opcodes (RFC 6455, 5.2).
  enum Opcode : int {
    kContinuation = 0,
    kText = 1,
    kBinary = 2,
    kClose = 8,
    kPing = 9,
    kPong = 10
  };

  // `link` must stay valid until OnDisconnected returns; `strand` runs the handler.
  WebSocketSession(asio::any_io_executor strand, uint64_t id, const SessionContext& context,
                   WebSocketLink* link);
  ~WebSocketSession() override;

  // Starts serving; with `admitted` false it answers SERVER_FULL and closes instead.
  void Start(bool admitted);
  // One received frame (`fin`: its final-fragment bit). Blocks while the send queue is
  // over its cap. Returns false when the connection should end now.
  bool OnFrame(int opcode, bool fin, const char* data, size_t size);
  // The connection is gone: stops the writer (joins it) and drops the handler's work.
  void OnDisconnected();

  void BeginShutdown() override;
  void Abort() override;
  uint64_t id() const override { return id_; }

 private:
  using Clock = std::chrono::steady_clock;

  // HandlerOutput (on the strand).
  void Send(protocol::ServerMessage message) override;
  uint64_t QueuedBytes() const override;
  void Close() override;

  void OnPayload(std::string payload);
  // The strand took a frame that OnFrame posted.
  void FrameDone();
  void OnFramingError(protocol::ErrorCode code, std::string why);
  void RunHandlerTask(const std::function<void()>& fn);
  void WriterLoop();
  void AfterWrite();
  void ArmTimer(Clock::time_point when);
  void OnTimer();
  // Ends the connection: the writer closes the link (after the queue if `flush`).
  void Finish(bool flush);

  const asio::any_io_executor strand_;
  asio::steady_timer timer_;
  const uint64_t id_;
  const SessionContext context_;
  WebSocketLink* const link_;
  std::unique_ptr<RequestHandler> handler_;  // strand only

  // Shared by the strand, the writer and the reader, under mutex_.
  mutable std::mutex mutex_;
  std::condition_variable wake_writer_, wake_reader_;
  std::deque<std::string> queue_;
  uint64_t queued_bytes_ = 0;
  bool writing_ = false;                          // the writer is inside SendBinary
  bool closing_ = false;                          // close the link once the queue is flushed
  bool close_now_ = false;                        // close the link without flushing
  bool link_closed_ = false;                      // the writer called link_->Close()
  bool gone_ = false;                             // OnDisconnected: the writer must stop
  uint64_t frames_posted_ = 0, frames_done_ = 0;  // OnFrame waits for the strand
  Clock::time_point last_write_;  // last write completion, or the start of a fresh write
  std::thread writer_;

  // Strand only.
  bool closed_ = false;  // the connection is gone or being closed: ignore input
  Clock::time_point accepted_, last_frame_, armed_for_;
};

}  // namespace cave
