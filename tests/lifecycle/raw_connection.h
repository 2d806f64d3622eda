// A protocol client for the lifecycle tests that shares no code with the reference
// client (client/net) or the server's framing (proto/frame_codec): plain POSIX sockets,
// the generated protobuf classes, and the delimited framing written out by hand from
// proto/cave/protocol.proto's transport comment, as an outside implementer would.
//
// Besides well-formed frames it can do what hostile or broken clients do: send any
// bytes (half a frame), shut down its sending side, close normally (FIN) or abortively
// (RST, through SO_LINGER 0), and not read.
//
// Thread safety: one connection belongs to one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "cave/protocol.pb.h"

namespace cave::test {

class RawConnection {
 public:
  enum class Status { kOk, kTimeout, kClosed, kReset, kBadFrame };

  RawConnection() = default;
  ~RawConnection();
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  // Connects to 127.0.0.1:port. False with *error on failure.
  bool Connect(uint16_t port, std::string* error);
  bool connected() const { return fd_ >= 0; }

  // The delimited frame of `message`: a base-128 varint length, then the message.
  static std::string Frame(const pb::ClientMessage& message);
  // Writes all of `bytes` (blocking, bounded by `timeout`). False on error or timeout.
  bool SendBytes(std::string_view bytes, std::chrono::milliseconds timeout);
  bool Send(const pb::ClientMessage& message, std::chrono::milliseconds timeout) {
    return SendBytes(Frame(message), timeout);
  }

  // Reads the next ServerMessage within `timeout`. kClosed: the server closed (EOF)
  // with no partial frame buffered; kBadFrame: an over-long or malformed length, an
  // unparsable message, or EOF inside a frame (the server broke the framing).
  Status Receive(pb::ServerMessage* out, std::chrono::milliseconds timeout);

  // Reads and discards until the server closes (EOF or reset) or `timeout`; true if it
  // closed.
  bool DrainUntilClosed(std::chrono::milliseconds timeout);

  // shutdown(SHUT_WR): the server sees end of stream, we can still read.
  void ShutdownWrite();
  // close(): a normal close (FIN; RST instead if unread data is pending, as TCP does).
  void Close();
  // An abortive close: SO_LINGER {1, 0} and close, so the kernel sends RST.
  void Reset();

  uint64_t bytes_received() const { return bytes_received_; }

 private:
  // Fills buffer_ with what arrives within `timeout`: kOk if something came.
  Status Fill(std::chrono::steady_clock::time_point deadline);

  int fd_ = -1;
  std::string buffer_;
  uint64_t bytes_received_ = 0;
};

}  // namespace cave::test
