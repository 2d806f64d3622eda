#include "proto/frame_codec.h"

namespace cave {

void AppendFrame(std::string_view payload, std::string* out) {
  uint64_t n = payload.size();
  while (n >= 0x80) {
    out->push_back(static_cast<char>((n & 0x7f) | 0x80));
    n >>= 7;
  }
  out->push_back(static_cast<char>(n));
  out->append(payload);
}

FrameDecoder::Status FrameDecoder::Next(std::string* payload) {
  if (failed_) return announced_ > max_ ? Status::kTooLarge : Status::kBadLength;
  // Parse the varint prefix.
  uint64_t length = 0;
  size_t i = pos_;
  int shift = 0;
  for (;;) {
    if (i >= buffer_.size()) return Status::kNeedMore;
    const uint8_t byte = static_cast<uint8_t>(buffer_[i++]);
    length |= static_cast<uint64_t>(byte & 0x7f) << shift;
    if ((byte & 0x80) == 0) break;
    shift += 7;
    if (shift >= 35) {
      failed_ = true;
      return Status::kBadLength;
    }
  }
  if (length > 0xffffffffu) {
    failed_ = true;
    return Status::kBadLength;
  }
  if (length > max_) {
    failed_ = true;
    announced_ = length;
    return Status::kTooLarge;
  }
  if (length == 0) {
    pos_ = i;
    return Status::kEmpty;
  }
  if (buffer_.size() - i < length) return Status::kNeedMore;
  payload->assign(buffer_, i, length);
  pos_ = i + length;
  // Drop consumed bytes once they dominate the buffer (amortised O(1) per byte).
  if (pos_ > 4096 && pos_ * 2 > buffer_.size()) {
    buffer_.erase(0, pos_);
    pos_ = 0;
  }
  return Status::kFrame;
}

}  // namespace cave
