// Bad input against the real cave-server: each bad input
// gets its defined answer, never disturbs the server, and after each one a well-formed
// client still gets a valid region). Each test sends one kind of bad input on its own
// connection, reads the answer (an Error with its code; the connection closed when the
// error is fatal, still usable when not), then runs `cave-client fetch`.
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/chunk/region.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"
#include "tests/common/base/failure_reason.h"

namespace cave::test {
namespace {

using Code = p::ErrorCode;

// Short timeouts so that the timeout tests are fast (the defaults are seconds and a
// minute); everything else as the server's defaults.
constexpr uint32_t kHandshakeMs = 500, kIdleMs = 1000;

std::string Varint(uint64_t v) {
  std::string out;
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
  return out;
}

std::string Frame(const std::string& payload) {
  return Varint(payload.size()) + payload;
}

class BadInputTest : public ::testing::Test {
 protected:
  enum class Fatal { kYes, kNo, kEither };

  // Config lines added by a derived fixture.
  virtual std::string ExtraConfig() const { return ""; }

  void SetUp() override {
    const std::string config = TestFile("server.conf");
    std::ofstream(config) << "handshake_timeout_ms = " << kHandshakeMs
                          << "\nidle_timeout_ms = " << kIdleMs << "\n"
                          << ExtraConfig();
    std::string error;
    ASSERT_TRUE(server_.Start({"--threads", "2", "--config", config}, &error)) << error;
    StreamClient probe;
    const std::optional<p::WorldInfo> info = ConnectAndHello(&probe, server_.port(), &error);
    ASSERT_TRUE(info) << error;
    info_ = *info;
    ASSERT_EQ(info_.limits.handshake_timeout_ms, kHandshakeMs);
    ASSERT_EQ(info_.limits.idle_timeout_ms, kIdleMs);
  }

  void TearDown() override {
    if (server_.port() == 0) return;
    // After every bad input: a well-formed client gets a valid region (one chunk at
    // spawn), and the server is alive to shut down cleanly.
    ExpectFetchSucceeds(server_.address(), info_.spawn, info_.spawn, "fetch_after");
    const ServerProcess::Stopped stopped = server_.Stop();
    EXPECT_EQ(stopped.exit_code, 0) << server_.Log();
    EXPECT_TRUE(stopped.stats.is_object()) << server_.Log();
    stats_ = stopped.stats;
  }

  // A new connection, handshaken or not.
  void Open(StreamClient* c, bool hello) {
    std::string error;
    if (hello) {
      ASSERT_TRUE(ConnectAndHello(c, server_.port(), &error)) << error;
    } else {
      ASSERT_TRUE(Connect(c, server_.port(), &error)) << error;
    }
  }

  void Send(StreamClient* c, const std::string& bytes) {
    std::string error;
    ASSERT_EQ(testing::FailureReason(c->SendBytes(bytes, kMessageTimeout)), "");
  }

  // The next message is an Error with `code` about `request_id`; when fatal, the server
  // then closes the connection; when not, the connection still answers a Ping.
  void ExpectError(StreamClient* c, Code code, Fatal fatal, uint32_t request_id = 0) {
    const StreamClient::Received r = c->Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    const auto* e = std::get_if<p::Error>(&r.message);
    ASSERT_TRUE(e) << "expected Error " << p::ErrorCodeName(code) << ", got " << Describe(r);
    EXPECT_EQ(e->code, code) << Describe(r);
    EXPECT_EQ(e->request_id, request_id) << Describe(r);
    EXPECT_FALSE(e->message.empty());
    EXPECT_EQ(e->scope, p::ScopeOf(code, e->fatal)) << Describe(r);
    if (fatal != Fatal::kEither) {
      EXPECT_EQ(e->fatal, fatal == Fatal::kYes) << Describe(r);
    }
    if (e->fatal) {
      ExpectClosed(c);
    } else {
      ExpectAlive(c);
    }
  }

  // The server closes the connection (possibly after an Error, which is then checked to
  // be fatal) within the timeout.
  void ExpectClosed(StreamClient* c) {
    const StreamClient::Received r = c->Receive(kMessageTimeout);
    if (r.status == StreamClient::Status::kOk) {
      const auto* e = std::get_if<p::Error>(&r.message);
      ASSERT_TRUE(e && e->fatal) << "expected the connection closed, got " << Describe(r);
      return ExpectClosed(c);
    }
    // A reset is a close too (the server may close with our bytes unread).
    EXPECT_TRUE(r.status == StreamClient::Status::kClosed ||
                r.status == StreamClient::Status::kError)
        << Describe(r);
  }

  void ExpectAlive(StreamClient* c) {
    std::string error;
    ASSERT_EQ(testing::FailureReason(c->Send(p::Ping{7}, kMessageTimeout)), "");
    const StreamClient::Received r = c->Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    ASSERT_TRUE(std::holds_alternative<p::Pong>(r.message)) << Describe(r);
    EXPECT_EQ(std::get<p::Pong>(r.message).nonce, 7u);
  }

  void ExpectBadRegion(const p::RegionRequest& request, Code code = Code::kBadRegion) {
    StreamClient c;
    Open(&c, true);
    std::string error;
    ASSERT_EQ(testing::FailureReason(c.Send(request, kMessageTimeout)), "");
    ExpectError(&c, code, Fatal::kNo, request.request_id);
  }

  p::RegionRequest Sphere(uint32_t id, const glm::dvec3& centre, double radius) {
    p::RegionRequest r;
    r.request_id = id;
    r.kind = p::RegionRequest::Kind::kSphere;
    r.centre = centre;
    r.radius = radius;
    return r;
  }

  // A region that keeps a request open for a while (hundreds of chunks).
  p::RegionRequest Big(uint32_t id) {
    return BoxRequest(id, info_.spawn - glm::dvec3(48, 16, 48),
                      info_.spawn + glm::dvec3(48, 16, 48));
  }

  ServerProcess server_;
  p::WorldInfo info_;
  nlohmann::json stats_;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST_F(BadInputTest, TruncatedFrameThenClose) {
  StreamClient c;
  Open(&c, true);
  // A frame announcing 100 bytes, 10 of them sent, then our side closed.
  Send(&c, Varint(100) + std::string(10, '\x01'));
  c.ShutdownSend();
  ExpectClosed(&c);
}

TEST_F(BadInputTest, AbsurdLengthPrefix) {
  StreamClient c;
  Open(&c, true);
  Send(&c, Varint(uint64_t{1} << 31));
  ExpectError(&c, Code::kFrameTooLarge, Fatal::kYes);
}

TEST_F(BadInputTest, LengthPrefixBeyondThirtyTwoBits) {
  StreamClient c;
  Open(&c, false);
  Send(&c, Varint(uint64_t{1} << 40));
  ExpectError(&c, Code::kBadFrame, Fatal::kYes);
}

TEST_F(BadInputTest, FrameJustAboveTheLimit) {
  StreamClient c;
  Open(&c, false);
  // A well-formed Hello whose name makes it one byte too large.
  p::Hello hello;
  hello.client_name = std::string(info_.limits.max_frame_bytes, 'x');
  std::string error;
  ASSERT_EQ(testing::FailureReason(c.Send(hello, kMessageTimeout)), "");
  ExpectError(&c, Code::kFrameTooLarge, Fatal::kYes);
}

TEST_F(BadInputTest, GarbageBytes) {
  StreamClient c;
  Open(&c, false);
  // 0xff never ends a varint: the length prefix itself is malformed.
  Send(&c, std::string(16, '\xff'));
  ExpectError(&c, Code::kBadFrame, Fatal::kYes);
}

TEST_F(BadInputTest, GarbagePayload) {
  StreamClient c;
  Open(&c, true);
  // A well-framed payload that is not a protobuf message.
  Send(&c, Frame(std::string(16, '\xff')));
  ExpectError(&c, Code::kBadMessage, Fatal::kEither);
}

TEST_F(BadInputTest, ZeroLengthFrame) {
  StreamClient c;
  Open(&c, true);
  Send(&c, Varint(0));
  ExpectError(&c, Code::kBadFrame, Fatal::kYes);
}

TEST_F(BadInputTest, UnknownMessageKind) {
  StreamClient c;
  Open(&c, true);
  // A ClientMessage holding only field 15 (varint 1): parsable, but no known kind.
  Send(&c, Frame(std::string("\x78\x01", 2)));
  ExpectError(&c, Code::kBadMessage, Fatal::kEither);
}

TEST_F(BadInputTest, RegionRequestWithoutARegion) {
  StreamClient c;
  Open(&c, true);
  // ClientMessage{region: RegionRequest{request_id: 1}}, neither box nor sphere: the
  // request is refused by its id, not the message as unreadable.
  Send(&c, Frame(std::string("\x12\x02\x08\x01", 4)));
  ExpectError(&c, Code::kBadRegion, Fatal::kNo, 1);
}

TEST_F(BadInputTest, OverlongClientNameIsFatal) {
  StreamClient c;
  Open(&c, false);
  std::string error;
  ASSERT_EQ(testing::FailureReason(
                c.Send(p::Hello{p::kProtocolVersion, std::string(65, 'n')}, kMessageTimeout)),
            "");
  ExpectError(&c, Code::kBadMessage, Fatal::kYes);
}

TEST_F(BadInputTest, HelloWithInvalidUtf8IsFatal) {
  StreamClient c;
  Open(&c, false);
  // ClientMessage{hello: Hello{protocol_version: 1, client_name: "\xff\xfe"}}: proto3
  // strings must be UTF-8, so it does not parse, and before the handshake that ends it.
  Send(&c, Frame(std::string("\x0a\x06\x08\x01\x12\x02\xff\xfe", 8)));
  ExpectError(&c, Code::kBadMessage, Fatal::kYes);
}

TEST_F(BadInputTest, RegionsPastTheWorldsEdgeAreClippedNotRefused) {
  // A sphere around a point just inside the world's corner: most of it is outside.
  StreamClient c;
  Open(&c, true);
  std::string error;
  ASSERT_EQ(testing::FailureReason(c.Send(Sphere(3, info_.bounds_max - 1.0, 30), kMessageTimeout)),
            "");
  for (;;) {
    const StreamClient::Received r = c.Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    if (std::holds_alternative<p::ChunkData>(r.message)) continue;
    const auto* done = std::get_if<p::RegionComplete>(&r.message);
    ASSERT_TRUE(done) << Describe(r);
    EXPECT_GT(done->chunks_total, 0u);
    EXPECT_EQ(done->chunks_sent, done->chunks_total);
    break;
  }
}

TEST_F(BadInputTest, NaNCoordinates) {
  ExpectBadRegion(BoxRequest(3, glm::dvec3(kNaN, 0, 0), glm::dvec3(1, 1, 1)));
  ExpectBadRegion(Sphere(4, glm::dvec3(0, kNaN, 0), 5));
  ExpectBadRegion(Sphere(5, info_.spawn, kNaN));
  p::RegionRequest focus = BoxRequest(6, info_.spawn, info_.spawn);
  focus.focus = glm::dvec3(0, 0, kNaN);
  ExpectBadRegion(focus);
}

TEST_F(BadInputTest, InfiniteCoordinates) {
  ExpectBadRegion(BoxRequest(3, glm::dvec3(-kInf, 0, 0), glm::dvec3(1, 1, 1)));
  ExpectBadRegion(BoxRequest(4, glm::dvec3(0, 0, 0), glm::dvec3(1, kInf, 1)));
  ExpectBadRegion(Sphere(5, info_.spawn, kInf));
}

TEST_F(BadInputTest, OutOfWorldCoordinates) {
  ExpectBadRegion(BoxRequest(3, glm::dvec3(1e12, 0, 0), glm::dvec3(1e12 + 1, 1, 1)));
  ExpectBadRegion(BoxRequest(4, glm::dvec3(-1e300, 0, 0), glm::dvec3(0, 1, 1)));
  ExpectBadRegion(Sphere(5, glm::dvec3(0, 0, 1e15), 1));
}

TEST_F(BadInputTest, NegativeRadius) {
  ExpectBadRegion(Sphere(3, info_.spawn, -1));
}

TEST_F(BadInputTest, InvertedBox) {
  ExpectBadRegion(BoxRequest(3, info_.spawn + glm::dvec3(0, 20, 0), info_.spawn));
}

TEST_F(BadInputTest, HugeBox) {
  // The whole world: far more chunks than one request may cover.
  const ChunkRange range = ChunkRangeOfBox(info_.bounds_min, info_.bounds_max, info_.voxel_size,
                                           static_cast<int>(info_.chunk_size));
  ASSERT_GT(range.Count(), info_.limits.max_chunks_per_request);
  ExpectBadRegion(BoxRequest(3, info_.bounds_min, info_.bounds_max), Code::kTooManyChunks);
}

TEST_F(BadInputTest, RegionRequestBeforeHello) {
  StreamClient c;
  Open(&c, false);
  std::string error;
  ASSERT_EQ(
      testing::FailureReason(c.Send(BoxRequest(1, info_.spawn, info_.spawn), kMessageTimeout)), "");
  ExpectError(&c, Code::kNotHandshaken, Fatal::kYes);
}

TEST_F(BadInputTest, WrongProtocolVersion) {
  StreamClient c;
  Open(&c, false);
  std::string error;
  ASSERT_EQ(
      testing::FailureReason(c.Send(p::Hello{p::kProtocolVersion + 1, "future"}, kMessageTimeout)),
      "");
  ExpectError(&c, Code::kBadProtocolVersion, Fatal::kYes);
}

TEST_F(BadInputTest, SecondHello) {
  StreamClient c;
  Open(&c, true);
  std::string error;
  ASSERT_EQ(testing::FailureReason(c.Send(p::Hello{}, kMessageTimeout)), "");
  ExpectError(&c, Code::kAlreadyHandshaken, Fatal::kEither);
}

TEST_F(BadInputTest, RequestIdZeroAndDuplicateIds) {
  StreamClient c;
  Open(&c, true);
  std::string error;
  ASSERT_EQ(
      testing::FailureReason(c.Send(BoxRequest(0, info_.spawn, info_.spawn), kMessageTimeout)), "");
  ExpectError(&c, Code::kDuplicateRequest, Fatal::kNo, 0);
  // Request 9 stays open (hundreds of chunks) while a second request 9 arrives.
  ASSERT_EQ(testing::FailureReason(c.Send(Big(9), kMessageTimeout)), "");
  ASSERT_EQ(testing::FailureReason(c.Send(Big(9), kMessageTimeout)), "");
  for (;;) {
    const StreamClient::Received r = c.Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    if (std::holds_alternative<p::ChunkData>(r.message)) continue;
    const auto* e = std::get_if<p::Error>(&r.message);
    ASSERT_TRUE(e) << Describe(r);
    EXPECT_EQ(e->code, Code::kDuplicateRequest) << Describe(r);
    EXPECT_EQ(e->request_id, 9u);
    EXPECT_FALSE(e->fatal);
    break;
  }
}

TEST_F(BadInputTest, CancelOfAnUnknownRequest) {
  StreamClient c;
  Open(&c, true);
  std::string error;
  ASSERT_EQ(testing::FailureReason(c.Send(p::Cancel{77}, kMessageTimeout)), "");
  ExpectError(&c, Code::kUnknownRequest, Fatal::kNo, 77);
}

TEST_F(BadInputTest, TooManyRequestsInFlight) {
  StreamClient c;
  Open(&c, true);
  std::string error;
  const uint32_t n = info_.limits.max_requests_in_flight;
  for (uint32_t id = 1; id <= n + 1; ++id) {
    ASSERT_EQ(testing::FailureReason(c.Send(Big(id), kMessageTimeout)), "");
  }
  for (;;) {
    const StreamClient::Received r = c.Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    if (std::holds_alternative<p::ChunkData>(r.message)) continue;
    const auto* e = std::get_if<p::Error>(&r.message);
    ASSERT_TRUE(e) << Describe(r);
    EXPECT_EQ(e->code, Code::kTooManyRequests) << Describe(r);
    EXPECT_EQ(e->request_id, n + 1);
    EXPECT_FALSE(e->fatal);
    break;
  }
}

// Sends `bytes` one byte at a time, `gap` apart, until the server answers; the answer
// must be a fatal TIMEOUT well before the bytes would have run out.
void ExpectTrickleTimesOut(StreamClient* c, const std::string& bytes, milliseconds gap) {
  const auto start = Clock::now();
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (!c->SendBytes(bytes.substr(i, 1), kMessageTimeout)) break;  // closed
    const StreamClient::Received r = c->Receive(gap);
    if (r.status == StreamClient::Status::kTimeout) continue;
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    const auto* e = std::get_if<p::Error>(&r.message);
    ASSERT_TRUE(e) << Describe(r);
    EXPECT_EQ(e->code, p::ErrorCode::kTimeout) << Describe(r);
    EXPECT_TRUE(e->fatal);
    EXPECT_LT(i + 1, bytes.size()) << "the whole frame got through";
    const StreamClient::Received closed = c->Receive(kMessageTimeout);
    EXPECT_NE(closed.status, StreamClient::Status::kOk) << Describe(closed);
    EXPECT_LT(Clock::now() - start, gap * bytes.size());
    return;
  }
  FAIL() << "no TIMEOUT for a trickle of " << bytes.size() << " bytes, one per " << gap.count()
         << " ms";
}

TEST_F(BadInputTest, TrickledHelloHitsTheHandshakeTimeout) {
  StreamClient c;
  Open(&c, false);
  const std::string hello = EncodeFrame(p::Hello{p::kProtocolVersion, "a very slow client"});
  ExpectTrickleTimesOut(&c, hello, milliseconds(kHandshakeMs / 3));
}

TEST_F(BadInputTest, TrickledFrameHitsTheIdleTimeout) {
  StreamClient c;
  Open(&c, true);
  const std::string ping = EncodeFrame(p::Ping{std::numeric_limits<uint64_t>::max()});
  ASSERT_GT(ping.size() * (kIdleMs / 3), 2 * kIdleMs);
  ExpectTrickleTimesOut(&c, ping, milliseconds(kIdleMs / 3));
}

TEST_F(BadInputTest, SilentConnectionsTimeOut) {
  StreamClient before, after;
  Open(&before, false);
  Open(&after, true);
  const auto start = Clock::now();
  ExpectError(&before, Code::kTimeout, Fatal::kYes);
  ExpectError(&after, Code::kTimeout, Fatal::kYes);
  EXPECT_LT(Clock::now() - start, milliseconds(kIdleMs * 5));
}

class ServerFullTest : public BadInputTest {
 protected:
  static constexpr uint32_t kMaxConnections = 3;
  std::string ExtraConfig() const override {
    return "max_connections = " + std::to_string(kMaxConnections) + "\n";
  }
};

TEST_F(ServerFullTest, ConnectionsBeyondTheLimitAreTurnedAway) {
  // Give the server a moment to see SetUp's probe connection close (it counts until
  // then).
  std::this_thread::sleep_for(milliseconds(300));
  {
    StreamClient held[kMaxConnections];
    for (StreamClient& c : held) Open(&c, true);
    StreamClient extra;
    Open(&extra, false);
    ExpectError(&extra, Code::kServerFull, Fatal::kYes);
    // The admitted ones are undisturbed.
    for (StreamClient& c : held) ExpectAlive(&c);
  }
  // Closed again: the fetch after the test gets a slot once the server has seen it.
  std::this_thread::sleep_for(milliseconds(300));
}

}  // namespace
}  // namespace cave::test
