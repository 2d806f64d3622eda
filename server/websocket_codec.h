// WebSocket framing (RFC 6455, 5.2) for the cave protocol over /ws: one ClientMessage or
// ServerMessage per binary frame (protocol.proto, Transport).
//
// WebSocketDecoder is FrameDecoder's counterpart for client frames: it takes bytes as
// they arrive and hands out whole binary payloads, unmasked. It judges a frame from its
// header alone: a binary frame announcing more than the cap is kTooLarge as soon as the
// length field is complete, before any payload is buffered (a peer may announce up to
// 2^63 bytes), and a frame the protocol has no use for is kBadFrame at once, with the
// reason in why(). Fatal statuses stick: the stream cannot be resynchronised.
//  - kBadFrame: a text frame, a fragmented message or a continuation frame (one message
//    per binary frame), an unknown opcode, reserved bits set (no extension is
//    negotiated), an unmasked frame (clients must mask: 5.1), a control frame over 125
//    bytes or fragmented (5.5);
//  - kEmpty: a binary frame with no payload (not fatal for the decoder; the session
//    treats it as fatal, as for TCP);
//  - kClose: a close frame (its payload is dropped);
//  - kPing: a ping, its payload (at most 125 bytes) unmasked in *payload: the session
//    answers with a pong carrying it (RFC 6455, 5.5.2);
//  - kControl: a pong, read and dropped (the protocol has its own Ping).
//
// Thread safety: a decoder belongs to one connection; not for concurrent use. The free
// functions are pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cave {

enum WebSocketOpcode : uint8_t {
  kWebSocketContinuation = 0,
  kWebSocketText = 1,
  kWebSocketBinary = 2,
  kWebSocketClose = 8,
  kWebSocketPing = 9,
  kWebSocketPong = 10,
};

// The header of a final, unmasked server frame of `opcode` with `size` payload bytes.
std::string WebSocketFrameHead(WebSocketOpcode opcode, uint64_t size);
// Appends a whole server frame (head and payload) to *out.
void AppendWebSocketFrame(WebSocketOpcode opcode, std::string_view payload, std::string* out);
// A close frame with status 1000 (normal closure, 7.4.1).
std::string WebSocketCloseFrame();

class WebSocketDecoder {
 public:
  enum class Status { kNeedMore, kFrame, kTooLarge, kBadFrame, kEmpty, kClose, kPing, kControl };

  explicit WebSocketDecoder(size_t max_frame_bytes) : max_(max_frame_bytes) {}

  void Feed(const char* data, size_t size) { buffer_.append(data, size); }
  // Extracts the next frame (kFrame and kPing: its payload in *payload).
  Status Next(std::string* payload);

  size_t buffered() const { return buffer_.size() - pos_; }
  // The payload length announced by the last kTooLarge header.
  uint64_t announced() const { return announced_; }
  // Why the last kBadFrame.
  const std::string& why() const { return why_; }

 private:
  Status Fail(Status status, std::string why);

  size_t max_;
  std::string buffer_;
  size_t pos_ = 0;
  uint64_t announced_ = 0;
  std::string why_;
  bool failed_ = false;
  Status failure_ = Status::kNeedMore;
};

}  // namespace cave
