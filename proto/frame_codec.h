// Frames of the streaming protocol: protobuf's standard delimited form, a base-128
// varint length (at most 5 bytes, value < 2^32) followed by that many bytes.
//
// FrameDecoder takes bytes as they arrive and hands out whole frames. It never holds
// more than one frame plus a few bytes: a length prefix above the cap is reported as
// soon as the prefix is complete, before any payload is buffered. Bytes from the network
// are untrusted: every failure is a status, never an assertion.
//
// Thread safety: a decoder belongs to one connection; not for concurrent use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cave {

// Appends varint(payload.size()) + payload to *out.
void AppendFrame(std::string_view payload, std::string* out);

class FrameDecoder {
 public:
  enum class Status {
    kNeedMore,   // no complete frame yet
    kFrame,      // *payload holds the next frame
    kTooLarge,   // the length prefix exceeds the cap (the stream cannot be resynchronised)
    kBadLength,  // the varint is longer than 5 bytes or above 2^32 - 1
    kEmpty,      // a zero-length frame
  };

  explicit FrameDecoder(size_t max_frame_bytes) : max_(max_frame_bytes) {}

  void Feed(const char* data, size_t size) { buffer_.append(data, size); }
  // Extracts the next frame. After kTooLarge or kBadLength the decoder stays failed.
  Status Next(std::string* payload);

  size_t buffered() const { return buffer_.size() - pos_; }
  // The length announced by the last kTooLarge prefix.
  uint64_t announced() const { return announced_; }

 private:
  size_t max_;
  std::string buffer_;
  size_t pos_ = 0;
  uint64_t announced_ = 0;
  bool failed_ = false;
};

}  // namespace cave
