// /ws against the real cave-server from a raw socket, framed by hand from RFC 6455 as an
// outside implementer would: the limits and deadlines are TCP's.
//  - a frame header announcing 2 GiB is FRAME_TOO_LARGE at once, and the server does not
//    grow by the announced size (it never buffers the payload);
//  - half a frame, then silence: TIMEOUT within the idle timeout, as over TCP;
//  - WebSocket and TCP connections share max_connections: the one over the limit gets
//    SERVER_FULL on either transport;
//  - connections that end in any way leave no descriptor, socket or busy thread.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/lifecycle/lifecycle_fixture.h"
#include "tests/lifecycle/process_probe.h"

namespace cave::test {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// A WebSocket client on a blocking POSIX socket.
class RawWebSocket {
 public:
  ~RawWebSocket() {
    if (fd_ >= 0) close(fd_);
  }
  // Connects to /ws on 127.0.0.1:port and completes the upgrade; false with *error.
  bool Open(uint16_t port, std::string* error) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      *error = "connect failed";
      return false;
    }
    // The key and its accept value are RFC 6455's own example (1.3).
    if (!SendBytes("GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                   "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                   "Sec-WebSocket-Version: 13\r\n\r\n")) {
      *error = "cannot send the upgrade";
      return false;
    }
    const auto deadline = Clock::now() + kReceiveTimeout;
    while (buffer_.find("\r\n\r\n") == std::string::npos) {
      if (!Fill(deadline)) {
        *error = "no upgrade answer: '" + buffer_ + "'";
        return false;
      }
    }
    const size_t end = buffer_.find("\r\n\r\n") + 4;
    const std::string answer = buffer_.substr(0, end);
    buffer_.erase(0, end);
    if (answer.rfind("HTTP/1.1 101", 0) != 0 ||
        answer.find("s3pPLMBiTxaQ9kYGzzhZRbK+xOo=") == std::string::npos) {
      *error = "upgrade refused: " + answer;
      return false;
    }
    return true;
  }

  // A masked binary frame of `payload` (RFC 6455, 5.2-5.3).
  static std::string Frame(const std::string& payload, uint8_t first = 0x82) {
    std::string out(1, static_cast<char>(first));
    const uint64_t n = payload.size();
    if (n < 126) {
      out.push_back(static_cast<char>(0x80 | n));
    } else if (n <= 0xffff) {
      out += {static_cast<char>(0xfe), static_cast<char>(n >> 8), static_cast<char>(n & 0xff)};
    } else {
      out.push_back(static_cast<char>(0xff));
      for (int s = 56; s >= 0; s -= 8) out.push_back(static_cast<char>((n >> s) & 0xff));
    }
    const char key[4] = {'\x0a', '\x0b', '\x0c', '\x0d'};
    out.append(key, 4);
    for (size_t i = 0; i < n; ++i) out.push_back(payload[i] ^ key[i & 3]);
    return out;
  }
  static std::string Frame(const pb::ClientMessage& m) { return Frame(m.SerializeAsString()); }

  bool SendBytes(const std::string& bytes) {
    return send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }

  // The next server frame: a binary one parsed into *out (true), or false on a close
  // frame, EOF or timeout; *closed says whether a close frame or EOF came.
  bool Receive(pb::ServerMessage* out, bool* closed, milliseconds timeout = kReceiveTimeout) {
    const auto deadline = Clock::now() + timeout;
    *closed = false;
    for (;;) {
      if (buffer_.size() >= 2) {
        const uint8_t first = static_cast<uint8_t>(buffer_[0]);
        uint64_t n = static_cast<uint8_t>(buffer_[1]) & 0x7f;
        size_t head = 2;
        if (n >= 126) {
          const size_t extra = n == 126 ? 2 : 8;
          if (buffer_.size() >= 2 + extra) {
            n = 0;
            for (size_t i = 0; i < extra; ++i) n = (n << 8) | static_cast<uint8_t>(buffer_[2 + i]);
            head += extra;
          } else {
            head = 0;
          }
        }
        if (head > 0 && buffer_.size() >= head + n) {
          const std::string payload = buffer_.substr(head, n);
          buffer_.erase(0, head + n);
          if ((first & 0x0f) == 0x8) {
            *closed = true;
            return false;
          }
          if ((first & 0x0f) == 0x2) return out->ParseFromString(payload);
          if ((first & 0x0f) == 0xa) pongs_.push_back(payload);
          continue;  // ping or pong
        }
      }
      if (!Fill(deadline)) {
        *closed = eof_;
        return false;
      }
    }
  }

  // The payloads of the pongs Receive() has passed over, in order.
  const std::vector<std::string>& pongs() const { return pongs_; }

  // Reads until EOF or `timeout`; true at EOF.
  bool WaitForEof(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!eof_) {
      if (!Fill(deadline) && !eof_) return false;
    }
    return true;
  }

 private:
  bool Fill(Clock::time_point deadline) {
    if (eof_) return false;
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) return false;
    char chunk[16384];
    const ssize_t n = recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    buffer_.append(chunk, static_cast<size_t>(n));
    return true;
  }

  int fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
  std::vector<std::string> pongs_;
};

// The fatal Error the server sends before closing, or a failure naming what came.
::testing::AssertionResult FatalError(RawWebSocket* ws, pb::ErrorCode code) {
  pb::ServerMessage m;
  bool closed = false;
  if (!ws->Receive(&m, &closed)) return ::testing::AssertionFailure() << "no message";
  if (!m.has_error()) return ::testing::AssertionFailure() << m.ShortDebugString();
  if (m.error().code() != code || !m.error().fatal()) {
    return ::testing::AssertionFailure() << m.ShortDebugString();
  }
  // Then the closing handshake: a close frame, then the end of the stream.
  if (ws->Receive(&m, &closed) || !closed) {
    return ::testing::AssertionFailure() << "no close frame after the error";
  }
  if (!ws->WaitForEof(kReceiveTimeout)) return ::testing::AssertionFailure() << "not closed";
  return ::testing::AssertionSuccess();
}

class WebSocketLifecycleTest : public ::testing::Test {
 protected:
  void Start(const std::string& extra_config = "") {
    std::string error;
    ASSERT_TRUE(server_.Start(
        {"--threads", "1", "--http-port", "0", "--config", WriteConfig(extra_config)}, &error))
        << error;
  }
  void OpenHello(RawWebSocket* ws) {
    std::string error;
    ASSERT_TRUE(ws->Open(server_.http_port(), &error)) << error;
    ASSERT_TRUE(ws->SendBytes(RawWebSocket::Frame(HelloMessage("ws lifecycle"))));
    pb::ServerMessage m;
    bool closed = false;
    ASSERT_TRUE(ws->Receive(&m, &closed));
    ASSERT_TRUE(m.has_world_info()) << m.ShortDebugString();
  }
  ServerProcess server_;
};

TEST_F(WebSocketLifecycleTest, AHugeFrameHeaderIsFrameTooLargeWithoutBufferingThePayload) {
  Start();
  RawWebSocket ws;
  ASSERT_NO_FATAL_FAILURE(OpenHello(&ws));
  const uint64_t rss_before = RssBytes(server_.pid());
  ASSERT_GT(rss_before, 0u);
  // A binary frame announcing 2 GiB - 1, its mask key and the first 64 KiB of payload.
  const uint64_t announced = (uint64_t{1} << 31) - 1;
  std::string head = {'\x82', '\xff'};
  for (int s = 56; s >= 0; s -= 8) head.push_back(static_cast<char>((announced >> s) & 0xff));
  head += std::string("\x01\x02\x03\x04", 4) + std::string(64 * 1024, 'x');
  ASSERT_TRUE(ws.SendBytes(head));
  EXPECT_TRUE(FatalError(&ws, pb::ERROR_CODE_FRAME_TOO_LARGE));
  // The same answer as TCP's decoder gives a prefix over the cap; the process did not
  // grow by anything like the announced size (a buffered frame would be 2 GiB).
  const uint64_t rss_after = RssBytes(server_.pid());
  EXPECT_LT(rss_after, rss_before + (64u << 20)) << rss_before << " -> " << rss_after;
  const ServerProcess::Stopped stopped = server_.Stop();
  EXPECT_EQ(stopped.exit_code, 0);
}

// A WebSocket ping is answered with a pong echoing its data (RFC 6455, 5.5.2), in order
// with the messages: it comes before the answer to a protocol Ping sent after it.
TEST_F(WebSocketLifecycleTest, APingIsAnsweredWithAPongCarryingItsData) {
  Start();
  RawWebSocket ws;
  ASSERT_NO_FATAL_FAILURE(OpenHello(&ws));
  ASSERT_TRUE(ws.SendBytes(RawWebSocket::Frame("are you there", 0x89) +
                           RawWebSocket::Frame(PingMessage(77))));
  pb::ServerMessage m;
  bool closed = false;
  ASSERT_TRUE(ws.Receive(&m, &closed));
  ASSERT_TRUE(m.has_pong()) << m.ShortDebugString();
  ASSERT_EQ(ws.pongs().size(), 1u);
  EXPECT_EQ(ws.pongs()[0], "are you there");
}

TEST_F(WebSocketLifecycleTest, HalfAFrameThenSilenceIsTimeoutWithinTheIdleTimeout) {
  Start();
  RawWebSocket ws;
  ASSERT_NO_FATAL_FAILURE(OpenHello(&ws));
  // The header and 3 of the 10 payload bytes of a Ping, and then nothing: the frame
  // deadline (idle_timeout_ms from its first byte) must end it, as for TCP.
  const std::string frame = RawWebSocket::Frame(PingMessage(1234567890123ull));
  ASSERT_GT(frame.size(), 9u);
  ASSERT_TRUE(ws.SendBytes(frame.substr(0, frame.size() - 3)));
  pb::ServerMessage m;
  bool closed = false;
  ASSERT_TRUE(ws.Receive(&m, &closed, milliseconds(kIdleTimeoutMs) + kReceiveTimeout))
      << "the server did not answer a stalled frame";
  ASSERT_TRUE(m.has_error()) << m.ShortDebugString();
  EXPECT_EQ(m.error().code(), pb::ERROR_CODE_TIMEOUT);
  EXPECT_TRUE(m.error().fatal());
  EXPECT_NE(m.error().message().find("a frame did not complete"), std::string::npos)
      << m.error().message();
  EXPECT_FALSE(ws.Receive(&m, &closed));
  EXPECT_TRUE(closed);
  EXPECT_TRUE(ws.WaitForEof(kReceiveTimeout));
}

TEST_F(WebSocketLifecycleTest, WebSocketAndTcpConnectionsShareMaxConnections) {
  Start("max_connections = 2");
  std::string error;
  auto first = std::make_unique<RawWebSocket>();
  ASSERT_NO_FATAL_FAILURE(OpenHello(first.get()));
  RawConnection tcp;
  pb::WorldInfo info;
  ASSERT_TRUE(Handshake(&tcp, server_.port(), &info, &error)) << error;
  // Two live: a third over WebSocket is answered SERVER_FULL, as over TCP...
  RawWebSocket third;
  ASSERT_TRUE(third.Open(server_.http_port(), &error)) << error;
  EXPECT_TRUE(FatalError(&third, pb::ERROR_CODE_SERVER_FULL));
  RawConnection tcp_third;
  ASSERT_TRUE(tcp_third.Connect(server_.port(), &error)) << error;
  pb::ServerMessage m;
  ASSERT_EQ(tcp_third.Receive(&m, kReceiveTimeout), RawConnection::Status::kOk);
  ASSERT_TRUE(m.has_error()) << m.ShortDebugString();
  EXPECT_EQ(m.error().code(), pb::ERROR_CODE_SERVER_FULL);
  // ...and once the WebSocket one closes, a WebSocket connection gets its place.
  ASSERT_TRUE(first->SendBytes(std::string("\x88\x82\x00\x00\x00\x00\x03\xe8", 8)));
  bool closed = false;
  EXPECT_FALSE(first->Receive(&m, &closed));
  EXPECT_TRUE(closed) << "the close frame is answered";
  first.reset();
  bool served = false;
  for (int i = 0; i < 50 && !served; ++i) {
    RawWebSocket again;
    ASSERT_TRUE(again.Open(server_.http_port(), &error)) << error;
    ASSERT_TRUE(again.SendBytes(RawWebSocket::Frame(HelloMessage())));
    ASSERT_TRUE(again.Receive(&m, &closed));
    served = m.has_world_info();
    if (!served) {
      EXPECT_EQ(m.error().code(), pb::ERROR_CODE_SERVER_FULL) << m.ShortDebugString();
      usleep(100000);
    }
  }
  EXPECT_TRUE(served) << "no place after the WebSocket connection closed";
}

TEST_F(WebSocketLifecycleTest, ClosedConnectionsLeaveNoDescriptorAndNoWork) {
  Start();
  const int baseline_fds = CountOpenFds(server_.pid());
  ASSERT_GT(baseline_fds, 0);
  // Each upgrade hands a duplicated socket to the server and a stand-in to the HTTP
  // library (websocket_endpoint.h): a leak of either shows here. Every third client
  // ends with a close frame, every third with a bad frame, the rest just hang up.
  for (int i = 0; i < 12; ++i) {
    RawWebSocket ws;
    ASSERT_NO_FATAL_FAILURE(OpenHello(&ws));
    if (i % 3 == 0) {
      ASSERT_TRUE(ws.SendBytes(std::string("\x88\x80\x00\x00\x00\x00", 6)));
      EXPECT_TRUE(ws.WaitForEof(kReceiveTimeout));
    } else if (i % 3 == 1) {
      ASSERT_TRUE(ws.SendBytes(RawWebSocket::Frame("text", 0x81)));
      EXPECT_TRUE(FatalError(&ws, pb::ERROR_CODE_BAD_FRAME));
    }
  }
  const Leftovers left = WaitForCleanup(server_.pid(), baseline_fds, milliseconds(15000));
  EXPECT_EQ(left.close_wait, 0);
  EXPECT_LE(left.fds, baseline_fds);
  // Nothing keeps running for them: neither the HTTP library's threads nor the server's.
  EXPECT_LT(CpuOver(server_.pid(), milliseconds(2000)), 0.1);
  const ServerProcess::Stopped stopped = server_.Stop();
  EXPECT_EQ(stopped.exit_code, 0);
}

}  // namespace
}  // namespace cave::test
