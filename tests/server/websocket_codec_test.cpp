// WebSocketDecoder and the server frame heads: masked binary frames in any split,
// the frames the protocol refuses, and the cap judged from the header alone.
#include "server/websocket_codec.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cave {
namespace {

using Status = WebSocketDecoder::Status;

// A client frame: `first` (FIN, RSV and opcode), masked with a fixed key unless `masked`
// is false, with `length` announced (default: the payload's).
std::string ClientFrame(uint8_t first, const std::string& payload, bool masked = true,
                        int64_t length = -1) {
  const uint64_t n = length < 0 ? payload.size() : static_cast<uint64_t>(length);
  std::string head = WebSocketFrameHead(kWebSocketBinary, n);  // reuse the length encoding
  head[0] = static_cast<char>(first);
  if (masked) head[1] = static_cast<char>(head[1] | 0x80);
  const char key[4] = {'\x12', '\x34', '\x56', '\x78'};
  if (!masked) return head + payload;
  std::string out = head + std::string(key, 4);
  for (size_t i = 0; i < payload.size(); ++i) out.push_back(payload[i] ^ key[i & 3]);
  return out;
}

TEST(WebSocketCodecTest, ServerHeadsUseTheShortestLength) {
  EXPECT_EQ(WebSocketFrameHead(kWebSocketBinary, 125), std::string("\x82\x7d"));
  EXPECT_EQ(WebSocketFrameHead(kWebSocketBinary, 126), std::string("\x82\x7e\x00\x7e", 4));
  EXPECT_EQ(WebSocketFrameHead(kWebSocketBinary, 65536),
            std::string("\x82\x7f\x00\x00\x00\x00\x00\x01\x00\x00", 10));
  EXPECT_EQ(WebSocketCloseFrame(), std::string("\x88\x02\x03\xe8"));
}

TEST(WebSocketCodecTest, MaskedBinaryFramesArriveWholeInAnySplit) {
  const std::string a(300, 'a'), b = "hello";
  const std::string bytes = ClientFrame(0x82, a) + ClientFrame(0x82, b);
  WebSocketDecoder d(1024);
  std::string payload;
  std::vector<std::string> got;
  for (char c : bytes) {
    d.Feed(&c, 1);
    for (Status s; (s = d.Next(&payload)) != Status::kNeedMore;) {
      ASSERT_EQ(s, Status::kFrame);
      got.push_back(payload);
    }
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got[1], b);
  EXPECT_EQ(d.buffered(), 0u);
}

TEST(WebSocketCodecTest, AnOverLongFrameIsRefusedFromItsHeaderAlone) {
  // Only the 10 header bytes of a frame announcing 2^31 bytes: no mask, no payload.
  const std::string head = ClientFrame(0x82, "", true, int64_t{1} << 31).substr(0, 10);
  WebSocketDecoder d(64 * 1024);
  d.Feed(head.data(), head.size());
  std::string payload;
  EXPECT_EQ(d.Next(&payload), Status::kTooLarge);
  EXPECT_EQ(d.announced(), uint64_t{1} << 31);
  EXPECT_EQ(d.Next(&payload), Status::kTooLarge) << "the failure sticks";
  // Exactly the cap is fine.
  WebSocketDecoder at_cap(300);
  const std::string frame = ClientFrame(0x82, std::string(300, 'x'));
  at_cap.Feed(frame.data(), frame.size());
  EXPECT_EQ(at_cap.Next(&payload), Status::kFrame);
}

TEST(WebSocketCodecTest, FramesOutsideTheProtocolAreBadFrames) {
  const struct {
    std::string bytes;
    const char* why;
  } cases[] = {
      {ClientFrame(0x81, "hi"), "text"},
      {ClientFrame(0x02, "hi"), "fragmented"},
      {ClientFrame(0x80, "hi"), "continuation"},
      {ClientFrame(0x83, "hi"), "unknown opcode"},
      {ClientFrame(0xc2, "hi"), "reserved"},
      {ClientFrame(0x82, "hi", false), "unmasked"},
      {ClientFrame(0x89, std::string(126, 'p')), "control"},
  };
  for (const auto& c : cases) {
    WebSocketDecoder d(1024);
    // The first two bytes decide: nothing after them is needed.
    d.Feed(c.bytes.data(), 2);
    std::string payload;
    EXPECT_EQ(d.Next(&payload), Status::kBadFrame) << c.why;
    EXPECT_NE(d.why().find(c.why), std::string::npos) << d.why();
  }
}

TEST(WebSocketCodecTest, ControlAndEmptyFramesAreReported) {
  const std::string bytes = ClientFrame(0x89, "ping") + ClientFrame(0x8a, "") +
                            ClientFrame(0x82, "") + ClientFrame(0x88, "\x03\xe8");
  WebSocketDecoder d(1024);
  d.Feed(bytes.data(), bytes.size());
  std::string payload;
  EXPECT_EQ(d.Next(&payload), Status::kPing);
  EXPECT_EQ(payload, "ping");  // unmasked, for the pong
  EXPECT_EQ(d.Next(&payload), Status::kControl);
  EXPECT_EQ(d.Next(&payload), Status::kEmpty);
  EXPECT_EQ(d.Next(&payload), Status::kClose);
  EXPECT_EQ(d.Next(&payload), Status::kNeedMore);
}

}  // namespace
}  // namespace cave
