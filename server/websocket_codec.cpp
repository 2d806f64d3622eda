#include "server/websocket_codec.h"

#include <utility>

namespace cave {

std::string WebSocketFrameHead(WebSocketOpcode opcode, uint64_t size) {
  std::string head(1, static_cast<char>(0x80 | opcode));  // FIN: one frame per message
  if (size < 126) {
    head.push_back(static_cast<char>(size));
  } else if (size <= 0xffff) {
    head.push_back(static_cast<char>(126));
    head.push_back(static_cast<char>(size >> 8));
    head.push_back(static_cast<char>(size & 0xff));
  } else {
    head.push_back(static_cast<char>(127));
    for (int shift = 56; shift >= 0; shift -= 8) {
      head.push_back(static_cast<char>((size >> shift) & 0xff));
    }
  }
  return head;
}

void AppendWebSocketFrame(WebSocketOpcode opcode, std::string_view payload, std::string* out) {
  out->append(WebSocketFrameHead(opcode, payload.size()));
  out->append(payload);
}

std::string WebSocketCloseFrame() {
  std::string frame;
  AppendWebSocketFrame(kWebSocketClose, std::string_view("\x03\xe8", 2), &frame);
  return frame;
}

WebSocketDecoder::Status WebSocketDecoder::Fail(Status status, std::string why) {
  failed_ = true;
  failure_ = status;
  why_ = std::move(why);
  return status;
}

WebSocketDecoder::Status WebSocketDecoder::Next(std::string* payload) {
  if (failed_) return failure_;
  const size_t available = buffer_.size() - pos_;
  if (available < 2) return Status::kNeedMore;
  const auto byte = [&](size_t i) { return static_cast<uint8_t>(buffer_[pos_ + i]); };
  const bool fin = (byte(0) & 0x80) != 0;
  const uint8_t opcode = byte(0) & 0x0f;
  const bool control = (opcode & 0x08) != 0;
  const uint8_t length7 = byte(1) & 0x7f;
  // Everything the first two bytes can tell, before waiting for more.
  if ((byte(0) & 0x70) != 0) return Fail(Status::kBadFrame, "reserved bits set (no extension)");
  if (opcode == kWebSocketText) {
    return Fail(Status::kBadFrame, "a text frame (the protocol is binary)");
  }
  if (control) {
    if (opcode != kWebSocketClose && opcode != kWebSocketPing && opcode != kWebSocketPong) {
      return Fail(Status::kBadFrame, "unknown opcode " + std::to_string(opcode));
    }
    if (!fin || length7 > 125) {
      return Fail(Status::kBadFrame, "a fragmented or over-long control frame");
    }
  } else {
    if (!fin) return Fail(Status::kBadFrame, "a fragmented message (one message per frame)");
    if (opcode == kWebSocketContinuation) {
      return Fail(Status::kBadFrame, "a continuation frame without a message");
    }
    if (opcode != kWebSocketBinary) {
      return Fail(Status::kBadFrame, "unknown opcode " + std::to_string(opcode));
    }
  }
  if ((byte(1) & 0x80) == 0) return Fail(Status::kBadFrame, "an unmasked client frame");
  // The payload length: 7 bits, or 16 or 64 more (network byte order).
  size_t header = 2;
  uint64_t length = length7;
  if (length7 >= 126) {
    const size_t extra = length7 == 126 ? 2 : 8;
    if (available < 2 + extra) return Status::kNeedMore;
    length = 0;
    for (size_t i = 0; i < extra; ++i) length = (length << 8) | byte(2 + i);
    header += extra;
  }
  // The cap, from the header alone: no payload byte is buffered for a frame too large.
  if (!control && length > max_) {
    announced_ = length;
    return Fail(Status::kTooLarge, "");
  }
  header += 4;  // the masking key
  if (available < header + length) return Status::kNeedMore;
  const size_t key = pos_ + header - 4;
  const size_t start = pos_ + header;
  pos_ = start + static_cast<size_t>(length);
  Status status = Status::kFrame;
  if (opcode == kWebSocketClose) {
    status = Status::kClose;
  } else if (opcode == kWebSocketPing) {
    // Its application data, unmasked: the pong must echo it (RFC 6455, 5.5.2).
    status = Status::kPing;
    payload->assign(buffer_, start, static_cast<size_t>(length));
    for (size_t i = 0; i < payload->size(); ++i) (*payload)[i] ^= buffer_[key + (i & 3)];
  } else if (control) {
    status = Status::kControl;
  } else if (length == 0) {
    status = Status::kEmpty;
  } else {
    payload->assign(buffer_, start, static_cast<size_t>(length));
    for (size_t i = 0; i < payload->size(); ++i) (*payload)[i] ^= buffer_[key + (i & 3)];
  }
  // Drop consumed bytes once they dominate the buffer (amortised O(1) per byte).
  if (pos_ > 4096 && pos_ * 2 > buffer_.size()) {
    buffer_.erase(0, pos_);
    pos_ = 0;
  }
  return status;
}

}  // namespace cave
