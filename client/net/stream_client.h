// A small blocking TCP client for the streaming protocol (proto/cave/protocol.proto):
// connect with a timeout, send ClientMessages (or raw bytes, for tests of bad input),
// receive whole ServerMessages with a timeout. Used by `cave-client fetch` and by the
// integration tests' raw-protocol clients.
//
// Every wait is bounded: Connect, Send and Receive each take a timeout. Receive keeps a
// partly received frame across a timeout, so a caller can wait in slices (to send a
// keep-alive Ping between them) without losing bytes. Frames from the server are
// decoded with a cap (kMaxServerFrameBytes, far above any chunk: a chunk mesh is tens
// of kilobytes) so a broken or hostile server cannot make the client buffer unbounded
// memory.
//
// Asio stays inside the .cpp (the header is plain C++), so users need not see it.
//
// Thread safety: one StreamClient belongs to one thread; not for concurrent use.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "common/base/expected.h"
#include "common/protocol/messages.h"

namespace cave {

// 32 MiB: a chunk of up to 128 voxels a side with dense surface stays well below it.
inline constexpr size_t kMaxServerFrameBytes = size_t{32} << 20;

struct HostPort {
  std::string host;
  uint16_t port = 0;
};

// Splits "HOST:PORT" (PORT 1..65535). Fails, quoting `text`, for a missing colon, an
// empty host or a bad port.
Expected<HostPort> ParseHostPort(const std::string& text);

class StreamClient {
 public:
  struct Options {
    size_t max_frame_bytes = kMaxServerFrameBytes;
    // SO_RCVBUF set before connecting, 0 for the system default. A small buffer lets a
    // test be a slow reader whose kernel does not soak up the server's stream.
    int receive_buffer_bytes = 0;
  };

  enum class Status {
    kOk,          // a message was received (Receive) or the bytes were sent (Send)
    kTimeout,     // nothing complete within the timeout; the connection is still usable
    kClosed,      // the server closed the connection (clean end of stream)
    kBadFrame,    // the server sent a malformed or oversized frame (connection closed)
    kBadMessage,  // a frame that is not a ServerMessage (connection still usable)
    kError,       // any other socket error, or not connected (connection closed)
  };

  struct Received {
    Status status = Status::kError;
    protocol::ServerMessage message;  // meaningful only with kOk
    std::string error;                // a reason for anything but kOk
  };

  StreamClient();
  explicit StreamClient(const Options& options);
  ~StreamClient();
  StreamClient(const StreamClient&) = delete;
  StreamClient& operator=(const StreamClient&) = delete;

  // Connects to host:port (a numeric address, or "localhost" for 127.0.0.1; other names
  // go through the system resolver, whose own timeout then applies). On failure or
  // timeout, the reason ("cannot connect to HOST:PORT: ...", "connecting to HOST:PORT
  // timed out"). Sets TCP_NODELAY (requests are small and latency matters). (The return
  // type is spelled cave::Status: in this class, Status is the receive status above.)
  cave::Status Connect(const std::string& host, uint16_t port, std::chrono::milliseconds timeout);

  // Frames and sends one message / sends raw bytes as they are. A failure ("not
  // connected", "sending timed out", "sending failed: ...") if the bytes could not all be
  // written within the timeout; the connection is then closed (a partial write leaves
  // the stream unusable).
  cave::Status Send(const protocol::ClientMessage& message, std::chrono::milliseconds timeout);
  cave::Status SendBytes(std::string_view bytes, std::chrono::milliseconds timeout);

  // The next whole message, waiting at most `timeout` for it.
  Received Receive(std::chrono::milliseconds timeout);

  // Half-closes the connection (no more sending; receiving goes on).
  void ShutdownSend();
  // Closes the connection at once; further calls fail with kError.
  void Close();

  bool connected() const;
  // Every byte read from the socket so far (frames, prefixes, handshake).
  uint64_t bytes_received() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cave
