#include "server/request_handler.h"

#include <cmath>
#include <limits>
#include <map>

#include <set>

#include <gtest/gtest.h>

#include "common/chunk/region.h"
#include "tests/common/protocol/small_world_info.h"
#include "tests/server/handler_fakes.h"

namespace cave {
namespace {

namespace p = protocol;
using p::ErrorCode;
using testing::FakeOutput;
using testing::FakeSource;
using testing::FakeStrand;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// 16 m chunks in a world of [-64, 64]^3 m (8 chunks per axis); the margin is one chunk,
// so coordinates in [-80, 80] are accepted.
p::WorldInfo TestWorld() {
  p::WorldInfo w = test::SmallWorldInfo();
  w.seed = 7;
  w.world_name = "test";
  return w;
}

ServerConfig TestConfig() {
  ServerConfig c;
  c.max_chunks_per_request = 64;
  c.max_requests_in_flight = 2;
  c.max_chunks_in_flight = 4;
  c.max_send_queue_bytes = 1000;
  return c;
}

p::RegionRequest Box(uint32_t id, glm::dvec3 lo, glm::dvec3 hi) {
  p::RegionRequest r;
  r.request_id = id;
  r.kind = p::RegionRequest::Kind::kBox;
  r.box_min = lo;
  r.box_max = hi;
  return r;
}

p::RegionRequest Sphere(uint32_t id, glm::dvec3 c, double radius) {
  p::RegionRequest r;
  r.request_id = id;
  r.kind = p::RegionRequest::Kind::kSphere;
  r.centre = c;
  r.radius = radius;
  return r;
}

class RequestHandlerTest : public ::testing::Test {
 protected:
  explicit RequestHandlerTest(ServerConfig config = TestConfig())
      : config_(config),
        handler_(config_, TestWorld(), 1, &source_, &out_, strand_.poster(), &stats_) {}

  void Hello() {
    handler_.OnMessage(p::Hello{});
    ASSERT_EQ(out_.All<p::WorldInfo>().size(), 1u);
    out_.sent.clear();
  }
  // Completes every queued job (with hash = 100 + job index) and runs the callbacks.
  void CompleteAll() {
    while (!source_.jobs.empty()) source_.Complete(0, 100);
    strand_.Run();
  }
  // The single error sent since the last clear.
  p::Error OnlyError() {
    const auto errors = out_.All<p::Error>();
    EXPECT_EQ(errors.size(), 1u);
    return errors.empty() ? p::Error{} : errors[0];
  }
  void ExpectRejected(const p::RegionRequest& r, ErrorCode code) {
    out_.sent.clear();
    handler_.OnMessage(r);
    const p::Error e = OnlyError();
    EXPECT_EQ(e.code, code) << e.message;
    EXPECT_EQ(e.request_id, r.request_id);
    EXPECT_FALSE(e.fatal);
    // A duplicate id rejects the message (the open request goes on); the others refuse
    // the request itself.
    EXPECT_EQ(e.scope, code == ErrorCode::kDuplicateRequest ? p::ErrorScope::kMessage
                                                            : p::ErrorScope::kRequest);
    EXPECT_FALSE(out_.closed);
    EXPECT_TRUE(source_.jobs.empty());
  }

  ServerConfig config_;
  FakeSource source_;
  FakeOutput out_;
  FakeStrand strand_;
  ServerStats stats_;
  RequestHandler handler_;
};

TEST_F(RequestHandlerTest, HelloIsAnsweredWithWorldInfo) {
  handler_.OnMessage(p::Hello{p::kProtocolVersion, "test client"});
  const auto infos = out_.All<p::WorldInfo>();
  ASSERT_EQ(infos.size(), 1u);
  EXPECT_EQ(infos[0].seed, 7u);
  EXPECT_EQ(infos[0].world_name, "test");
  EXPECT_TRUE(handler_.handshaken());
}

TEST_F(RequestHandlerTest, WrongProtocolVersionIsFatal) {
  handler_.OnMessage(p::Hello{2, ""});
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kBadProtocolVersion);
  EXPECT_TRUE(e.fatal);
  EXPECT_TRUE(out_.closed);
  EXPECT_FALSE(handler_.handshaken());
  // Nothing more is answered after the close.
  handler_.OnMessage(p::Hello{});
  EXPECT_EQ(out_.sent.size(), 1u);
}

TEST_F(RequestHandlerTest, SecondHelloIsAnErrorButNotFatal) {
  Hello();
  handler_.OnMessage(p::Hello{});
  EXPECT_EQ(OnlyError().code, ErrorCode::kAlreadyHandshaken);
  EXPECT_FALSE(out_.closed);
  EXPECT_EQ(stats_.errors[static_cast<size_t>(ErrorCode::kAlreadyHandshaken)].load(), 1u);
}

TEST_F(RequestHandlerTest, AnythingBeforeHelloIsFatal) {
  handler_.OnMessage(p::Ping{1});
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kNotHandshaken);
  EXPECT_TRUE(e.fatal);
  EXPECT_TRUE(out_.closed);
  EXPECT_TRUE(out_.All<p::Pong>().empty());
}

TEST_F(RequestHandlerTest, RegionBeforeHelloIsFatalAndStartsNoWork) {
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(1)));
  EXPECT_EQ(OnlyError().code, ErrorCode::kNotHandshaken);
  EXPECT_TRUE(source_.jobs.empty());
}

TEST_F(RequestHandlerTest, PingIsAnsweredWithTheNonce) {
  Hello();
  handler_.OnMessage(p::Ping{0xfeedull});
  const auto pongs = out_.All<p::Pong>();
  ASSERT_EQ(pongs.size(), 1u);
  EXPECT_EQ(pongs[0].nonce, 0xfeedull);
}

TEST_F(RequestHandlerTest, BadMessageAfterHelloIsAnsweredAndNotFatal) {
  Hello();
  out_.sent.clear();
  handler_.OnBadMessage("garbage");
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kBadMessage);
  EXPECT_EQ(e.scope, p::ErrorScope::kMessage);
  EXPECT_FALSE(e.fatal);
  EXPECT_FALSE(out_.closed);
  handler_.OnMessage(p::Ping{4});  // the connection still works
  EXPECT_EQ(out_.All<p::Pong>().size(), 1u);
}

TEST_F(RequestHandlerTest, BadMessageBeforeHelloIsFatal) {
  // E.g. a Hello whose name is not valid UTF-8 (protobuf refuses to parse it).
  handler_.OnBadMessage("not a parsable ClientMessage");
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kBadMessage);
  EXPECT_TRUE(e.fatal);
  EXPECT_EQ(e.scope, p::ErrorScope::kConnection);
  EXPECT_TRUE(out_.closed);
}

TEST_F(RequestHandlerTest, OverlongClientNameIsFatal) {
  handler_.OnMessage(p::Hello{p::kProtocolVersion, std::string(65, 'n')});
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kBadMessage);
  EXPECT_TRUE(e.fatal);
  EXPECT_TRUE(out_.closed);
  EXPECT_FALSE(handler_.handshaken());
}

TEST_F(RequestHandlerTest, ClientNameOfExactlyTheLimitIsAccepted) {
  handler_.OnMessage(p::Hello{p::kProtocolVersion, std::string(64, 'n')});
  EXPECT_TRUE(handler_.handshaken());
  EXPECT_EQ(out_.All<p::WorldInfo>().size(), 1u);
}

TEST_F(RequestHandlerTest, FatalFrameErrorsCloseAndDropWork) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(20)));
  ASSERT_FALSE(source_.jobs.empty());
  out_.sent.clear();
  handler_.OnFatal(ErrorCode::kFrameTooLarge, "too big");
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kFrameTooLarge);
  EXPECT_TRUE(e.fatal);
  EXPECT_TRUE(out_.closed);
  EXPECT_TRUE(source_.jobs.empty());  // swept: their cancel flags were set
  // Chunks of the dropped request that come back later are not sent.
  strand_.Run();
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());
  EXPECT_FALSE(handler_.busy());
}

TEST_F(RequestHandlerTest, NonFiniteAndOutOfWorldRegionsAreBadRegions) {
  Hello();
  ExpectRejected(Box(1, glm::dvec3(kNaN, 0, 0), glm::dvec3(1)), ErrorCode::kBadRegion);
  ExpectRejected(Box(1, glm::dvec3(0), glm::dvec3(1, kInf, 1)), ErrorCode::kBadRegion);
  ExpectRejected(Box(1, glm::dvec3(0), glm::dvec3(1, 1, -kInf)), ErrorCode::kBadRegion);
  // The reach: the bounds (+-64) grown by their largest extent (128) on every side.
  ExpectRejected(Box(1, glm::dvec3(0), glm::dvec3(193, 1, 1)), ErrorCode::kBadRegion);
  ExpectRejected(Box(1, glm::dvec3(-1e300), glm::dvec3(1)), ErrorCode::kBadRegion);
  ExpectRejected(Sphere(1, glm::dvec3(0), 193), ErrorCode::kBadRegion);
  ExpectRejected(Sphere(1, glm::dvec3(0, kNaN, 0), 5), ErrorCode::kBadRegion);
  ExpectRejected(Sphere(1, glm::dvec3(0), kNaN), ErrorCode::kBadRegion);
  ExpectRejected(Sphere(1, glm::dvec3(0), kInf), ErrorCode::kBadRegion);
  p::RegionRequest r = Box(1, glm::dvec3(0), glm::dvec3(1));
  r.focus = glm::dvec3(0, 0, kNaN);
  ExpectRejected(r, ErrorCode::kBadRegion);
  r.focus = glm::dvec3(0, 0, 193);
  ExpectRejected(r, ErrorCode::kBadRegion);
  p::RegionRequest none = Box(1, glm::dvec3(0), glm::dvec3(1));
  none.kind = p::RegionRequest::Kind::kNone;  // neither box nor sphere on the wire
  ExpectRejected(none, ErrorCode::kBadRegion);
}

TEST_F(RequestHandlerTest, RegionsPastTheWorldsEdgeAreClipped) {
  Hello();
  // A box reaching 17 m past the +x edge (64) gets only the chunks meeting the bounds:
  // x chunks 3 and 4 (4 covers [64, 80) and touches the bound), not 5.
  out_.sent.clear();
  handler_.OnMessage(Box(1, glm::dvec3(50, 0, 0), glm::dvec3(81, 1, 1)));
  EXPECT_TRUE(out_.All<p::Error>().empty());
  std::set<int> xs;
  for (const ChunkJob& j : source_.jobs) xs.insert(j.key.x);
  EXPECT_EQ(xs, (std::set<int>{3, 4}));
  CompleteAll();
  ASSERT_EQ(out_.All<p::RegionComplete>().size(), 1u);
  EXPECT_EQ(out_.All<p::RegionComplete>()[0].chunks_total, 2u);
  // A sphere poking out is clipped the same way.
  out_.sent.clear();
  handler_.OnMessage(Sphere(2, glm::dvec3(75, 0, 0), 10));
  EXPECT_TRUE(out_.All<p::Error>().empty());
  for (const ChunkJob& j : source_.jobs) EXPECT_LE(j.key.x, 4);
  CompleteAll();
  // Wholly outside the world but within its reach: answered at once with no chunks.
  out_.sent.clear();
  handler_.OnMessage(Box(3, glm::dvec3(100), glm::dvec3(120)));
  EXPECT_TRUE(source_.jobs.empty());
  const auto done = out_.All<p::RegionComplete>();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].request_id, 3u);
  EXPECT_EQ(done[0].chunks_total, 0u);
  EXPECT_FALSE(done[0].cancelled);
}

TEST_F(RequestHandlerTest, InvertedBoxAndNonPositiveRadiusAreBadRegions) {
  Hello();
  ExpectRejected(Box(1, glm::dvec3(0, 5, 0), glm::dvec3(1, 4, 1)), ErrorCode::kBadRegion);
  ExpectRejected(Sphere(1, glm::dvec3(0), -3), ErrorCode::kBadRegion);
}

TEST_F(RequestHandlerTest, RadiusZeroIsThePointsChunks) {
  Hello();
  out_.sent.clear();
  handler_.OnMessage(Sphere(1, glm::dvec3(8, 8, 8), 0));  // inside chunk (0, 0, 0)
  EXPECT_TRUE(out_.All<p::Error>().empty());
  ASSERT_EQ(source_.jobs.size(), 1u);
  EXPECT_EQ(source_.jobs[0].key, (ChunkKey{0, 0, 0}));
}

TEST_F(RequestHandlerTest, RegionsOverTheChunkLimitAreRefused) {
  Hello();
  // 5 x 5 x 3 = 75 chunks > 64.
  ExpectRejected(Box(1, glm::dvec3(-40, -40, -16), glm::dvec3(40, 40, 16)),
                 ErrorCode::kTooManyChunks);
  // The whole grown world: 10^3 chunks.
  ExpectRejected(Box(1, glm::dvec3(-80), glm::dvec3(79)), ErrorCode::kTooManyChunks);
  // A sphere whose box has 5^3 = 125 chunks (< 8 x 64) but which meets more than 64.
  ExpectRejected(Sphere(1, glm::dvec3(8), 39), ErrorCode::kTooManyChunks);
  // A held list over the limit.
  p::RegionRequest r = Box(1, glm::dvec3(0), glm::dvec3(1));
  r.held.resize(65);
  ExpectRejected(r, ErrorCode::kTooManyChunks);
  // Exactly at the limit is fine: 4 x 4 x 4.
  out_.sent.clear();
  handler_.OnMessage(Box(1, glm::dvec3(-32), glm::dvec3(31)));
  EXPECT_TRUE(out_.All<p::Error>().empty());
}

TEST_F(RequestHandlerTest, RequestIdsMustBePositiveAndUnique) {
  Hello();
  ExpectRejected(Box(0, glm::dvec3(0), glm::dvec3(1)), ErrorCode::kDuplicateRequest);
  handler_.OnMessage(Box(5, glm::dvec3(0), glm::dvec3(1)));
  const size_t jobs = source_.jobs.size();
  out_.sent.clear();
  handler_.OnMessage(Box(5, glm::dvec3(20), glm::dvec3(21)));
  EXPECT_EQ(OnlyError().code, ErrorCode::kDuplicateRequest);
  EXPECT_EQ(source_.jobs.size(), jobs);
}

TEST_F(RequestHandlerTest, OpenRequestsAreLimited) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(1)));
  handler_.OnMessage(Box(2, glm::dvec3(0), glm::dvec3(1)));
  const size_t jobs = source_.jobs.size();
  out_.sent.clear();
  handler_.OnMessage(Box(3, glm::dvec3(0), glm::dvec3(1)));
  EXPECT_EQ(OnlyError().code, ErrorCode::kTooManyRequests);
  EXPECT_EQ(source_.jobs.size(), jobs);
  // Once one completes, a new one is accepted.
  CompleteAll();
  out_.sent.clear();
  handler_.OnMessage(Box(3, glm::dvec3(0), glm::dvec3(1)));
  EXPECT_TRUE(out_.All<p::Error>().empty());
}

TEST_F(RequestHandlerTest, ChunksAreSentNearestFirstWhateverOrderTheyArriveIn) {
  Hello();
  // Three chunks along x; focus in the last one.
  p::RegionRequest r = Box(9, glm::dvec3(0, 0, 0), glm::dvec3(47, 1, 1));
  r.focus = glm::dvec3(40, 8, 8);
  handler_.OnMessage(r);
  ASSERT_EQ(source_.jobs.size(), 3u);
  EXPECT_EQ(source_.jobs[0].key, (ChunkKey{2, 0, 0}));  // submitted nearest-first too
  EXPECT_LT(source_.jobs[0].priority, source_.jobs[1].priority);
  // The farthest arrives first, then the middle, then the nearest.
  source_.Complete(2, 1);
  source_.Complete(1, 2);
  strand_.Run();
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());  // waiting for the nearest
  source_.Complete(0, 3);
  strand_.Run();
  const auto chunks = out_.All<p::ChunkData>();
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[0].key, (ChunkKey{2, 0, 0}));
  EXPECT_EQ(chunks[0].hash, 3u);
  EXPECT_EQ(chunks[1].key, (ChunkKey{1, 0, 0}));
  EXPECT_EQ(chunks[2].key, (ChunkKey{0, 0, 0}));
  EXPECT_EQ(chunks[2].mesh, "chunk (0, 0, 0)");
  EXPECT_EQ(chunks[2].request_id, 9u);
  // RegionComplete comes last.
  ASSERT_TRUE(std::holds_alternative<p::RegionComplete>(out_.sent.back()));
  const auto done = std::get<p::RegionComplete>(out_.sent.back());
  EXPECT_EQ(done.request_id, 9u);
  EXPECT_EQ(done.chunks_total, 3u);
  EXPECT_EQ(done.chunks_sent, 3u);
  EXPECT_FALSE(done.cancelled);
  EXPECT_FALSE(handler_.busy());
  EXPECT_EQ(stats_.chunks_sent.load(), 3u);
  EXPECT_EQ(stats_.requests.load(), 1u);
}

TEST_F(RequestHandlerTest, SphereRequestsStreamChunksOfSphere) {
  Hello();
  handler_.OnMessage(Sphere(1, glm::dvec3(8), 8.6));
  const std::vector<ChunkKey> expected = ChunksOfSphere(glm::dvec3(8), 8.6, 0.5, 32);
  ASSERT_EQ(expected.size(), 7u);
  size_t sent = 0;
  for (int round = 0; round < 4 && sent < expected.size(); ++round) {
    CompleteAll();
    sent = out_.All<p::ChunkData>().size();
  }
  const auto done = out_.All<p::RegionComplete>();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].chunks_total, 7u);
  EXPECT_EQ(done[0].chunks_sent, 7u);
  EXPECT_EQ(out_.All<p::ChunkData>()[0].key, (ChunkKey{0, 0, 0}));  // the centre's chunk
}

TEST_F(RequestHandlerTest, ChunksInFlightPerConnectionAreCapped) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(47, 31, 1)));  // 3 x 2 = 6 chunks
  handler_.OnMessage(Box(2, glm::dvec3(0), glm::dvec3(1)));          // 1 more
  EXPECT_EQ(source_.jobs.size(), 4u);                                // the cap
  source_.Complete(0, 1);
  EXPECT_EQ(source_.jobs.size(), 3u);  // not yet on the strand
  strand_.Run();
  EXPECT_EQ(source_.jobs.size(), 4u);  // one sent, one more submitted
  // Both requests get their turn: request 2's chunk was among the first four.
  bool request2 = false;
  for (int i = 0; i < 4 && !request2; ++i) {
    CompleteAll();
    request2 = !out_.All<p::RegionComplete>().empty();
  }
  EXPECT_TRUE(request2);
  CompleteAll();
  CompleteAll();
  EXPECT_EQ(out_.All<p::RegionComplete>().size(), 2u);
  EXPECT_EQ(out_.All<p::ChunkData>().size(), 7u);
}

TEST_F(RequestHandlerTest, FullSendQueueHoldsBackSendingAndSubmitting) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(47, 31, 1)));  // 6 chunks
  ASSERT_EQ(source_.jobs.size(), 4u);
  out_.queued = 1000;  // at the cap
  CompleteAll();
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());
  EXPECT_TRUE(source_.jobs.empty());  // nothing new submitted while congested
  EXPECT_TRUE(handler_.busy());
  handler_.OnSendProgress();  // still congested: nothing moves
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());
  out_.queued = 999;
  handler_.OnSendProgress();
  // Sending is checked before each chunk; the fake queue does not grow, so all four go.
  EXPECT_EQ(out_.All<p::ChunkData>().size(), 4u);
  EXPECT_EQ(source_.jobs.size(), 2u);
  CompleteAll();
  EXPECT_EQ(out_.All<p::RegionComplete>().size(), 1u);
}

TEST_F(RequestHandlerTest, HeldChunksWithTheCurrentHashAreSkipped) {
  Hello();
  p::RegionRequest r = Box(1, glm::dvec3(0), glm::dvec3(47, 1, 1));  // chunks x = 0, 1, 2
  r.held.push_back({{0, 0, 0}, 100});                                // current hash: skipped
  r.held.push_back({{1, 0, 0}, 999});                                // stale hash: sent
  handler_.OnMessage(r);
  CompleteAll();
  const auto chunks = out_.All<p::ChunkData>();
  ASSERT_EQ(chunks.size(), 2u);
  for (const auto& c : chunks) EXPECT_NE(c.key, (ChunkKey{0, 0, 0}));
  const auto done = out_.All<p::RegionComplete>();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].chunks_total, 3u);
  EXPECT_EQ(done[0].chunks_sent, 2u);
  EXPECT_EQ(done[0].chunks_skipped, 1u);
  EXPECT_EQ(stats_.chunks_skipped.load(), 1u);
}

TEST_F(RequestHandlerTest, CancelStopsTheRequestAndFreesItsPlaces) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(47, 31, 1)));  // 6 chunks
  ASSERT_EQ(source_.jobs.size(), 4u);
  source_.Complete(0, 1);  // one arrives (callback still queued on the strand)
  handler_.OnMessage(p::Cancel{1});
  EXPECT_GE(source_.sweeps, 1);
  EXPECT_TRUE(source_.jobs.empty());  // the three queued ones were swept
  const auto done = out_.All<p::RegionComplete>();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].cancelled);
  EXPECT_EQ(done[0].chunks_total, 6u);
  strand_.Run();  // the late chunk and the swept ones come back: not sent
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());
  EXPECT_FALSE(handler_.busy());
  // The id may be reused, and the full in-flight cap is available again.
  out_.sent.clear();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(47, 31, 1)));
  EXPECT_TRUE(out_.All<p::Error>().empty());
  EXPECT_EQ(source_.jobs.size(), 4u);
}

TEST_F(RequestHandlerTest, LateChunksOfACancelledRequestDoNotLeakIntoItsSuccessor) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(1)));
  ASSERT_EQ(source_.jobs.size(), 1u);
  ChunkJob old = std::move(source_.jobs[0]);  // "generating": not swept
  source_.jobs.clear();
  handler_.OnMessage(p::Cancel{1});
  handler_.OnMessage(Box(1, glm::dvec3(20), glm::dvec3(21)));  // same id, other chunk
  auto chunk = std::make_shared<CachedChunk>();
  chunk->hash = 5;
  old.done(chunk);
  strand_.Run();
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());
  CompleteAll();
  const auto chunks = out_.All<p::ChunkData>();
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].key, (ChunkKey{1, 1, 1}));
}

TEST_F(RequestHandlerTest, CancelOfAnUnknownRequestIsNotFatal) {
  Hello();
  handler_.OnMessage(p::Cancel{42});
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kUnknownRequest);
  EXPECT_EQ(e.request_id, 42u);
  EXPECT_FALSE(e.fatal);
  EXPECT_EQ(e.scope, p::ErrorScope::kMessage);
  EXPECT_FALSE(out_.closed);
}

TEST_F(RequestHandlerTest, AbandonedChunkOfALiveRequestIsAnInternalError) {
  Hello();
  handler_.OnMessage(Box(3, glm::dvec3(0), glm::dvec3(1)));
  ASSERT_EQ(source_.jobs.size(), 1u);
  source_.jobs[0].done(nullptr);  // as Scheduler::Stop does
  source_.jobs.clear();
  strand_.Run();
  const p::Error e = OnlyError();
  EXPECT_EQ(e.code, ErrorCode::kInternal);
  EXPECT_EQ(e.request_id, 3u);
  EXPECT_EQ(e.scope, p::ErrorScope::kRequest);
  // The error ends the request: no RegionComplete follows it.
  EXPECT_TRUE(out_.All<p::RegionComplete>().empty());
  EXPECT_FALSE(handler_.busy());
}

TEST_F(RequestHandlerTest, ShutdownSaysGoodbyeFinishesInFlightChunksAndCloses) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(47, 31, 1)));  // 6 chunks, 4 in flight
  handler_.BeginShutdown();
  ASSERT_TRUE(std::holds_alternative<p::Goodbye>(out_.sent.back()));
  out_.sent.clear();
  handler_.OnMessage(Box(2, glm::dvec3(0), glm::dvec3(1)));
  EXPECT_EQ(OnlyError().code, ErrorCode::kShuttingDown);
  EXPECT_FALSE(out_.closed);
  CompleteAll();
  EXPECT_EQ(out_.All<p::ChunkData>().size(), 4u);  // the ones in flight
  EXPECT_TRUE(source_.jobs.empty());               // nothing new
  const auto done = out_.All<p::RegionComplete>();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].cancelled);
  EXPECT_EQ(done[0].chunks_sent, 4u);
  EXPECT_TRUE(out_.closed);
}

TEST_F(RequestHandlerTest, ShutdownBeforeHelloClosesAtOnce) {
  handler_.BeginShutdown();
  EXPECT_EQ(out_.All<p::Goodbye>().size(), 1u);
  EXPECT_TRUE(out_.closed);
}

TEST_F(RequestHandlerTest, ClosedConnectionCancelsItsJobs) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(0), glm::dvec3(47, 31, 1)));
  ASSERT_EQ(source_.jobs.size(), 4u);
  const CancelFlag flag = source_.jobs[0].cancelled;
  ChunkJob running = std::move(source_.jobs[0]);  // "generating": out of the queue
  source_.jobs.erase(source_.jobs.begin());
  handler_.OnClosed();
  EXPECT_TRUE(flag->load());
  EXPECT_TRUE(source_.jobs.empty());  // the other three were swept
  auto chunk = std::make_shared<CachedChunk>();
  running.done(chunk);
  strand_.Run();
  EXPECT_TRUE(out_.All<p::ChunkData>().empty());
}

// The encoding of a connection's chunks: the first the client lists that the server
// offers, else raw; every chunk carries it and shares the cached bytes.
TEST_F(RequestHandlerTest, ChunksComeInTheFirstAcceptedEncodingWithoutACopy) {
  p::Hello hello;
  hello.encodings = {static_cast<MeshEncoding>(9), MeshEncoding::kMeshopt, MeshEncoding::kRaw};
  handler_.OnMessage(hello);
  handler_.OnMessage(Box(1, glm::dvec3(1), glm::dvec3(2)));
  ASSERT_EQ(source_.jobs.size(), 1u);
  EXPECT_EQ(source_.jobs[0].encoding, MeshEncoding::kMeshopt);
  source_.Complete(0, 5);
  strand_.Run();
  const auto chunks = out_.All<p::ChunkData>();
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].encoding, MeshEncoding::kMeshopt);
  // The message points at the cache's buffer: nothing was copied.
  EXPECT_EQ(chunks[0].mesh.shared().get(), &source_.last->bytes);
  EXPECT_EQ(stats_.mesh_bytes[static_cast<size_t>(MeshEncoding::kMeshopt)].load(),
            source_.last->bytes.size());
}

TEST_F(RequestHandlerTest, AClientNamingNoEncodingGetsRaw) {
  Hello();
  handler_.OnMessage(Box(1, glm::dvec3(1), glm::dvec3(2)));
  ASSERT_EQ(source_.jobs.size(), 1u);
  EXPECT_EQ(source_.jobs[0].encoding, MeshEncoding::kRaw);
  CompleteAll();
  const auto chunks = out_.All<p::ChunkData>();
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].encoding, MeshEncoding::kRaw);
}

TEST(RequestHandlerEncoding, AnEncodingTheServerDoesNotOfferFallsBackToRaw) {
  p::WorldInfo world = TestWorld();
  world.encodings = {MeshEncoding::kRaw};
  FakeSource source;
  FakeOutput out;
  FakeStrand strand;
  RequestHandler handler(TestConfig(), world, 1, &source, &out, strand.poster(), nullptr);
  p::Hello hello;
  hello.encodings = {MeshEncoding::kMeshopt};
  handler.OnMessage(hello);
  handler.OnMessage(Box(1, glm::dvec3(1), glm::dvec3(2)));
  ASSERT_EQ(source.jobs.size(), 1u);
  EXPECT_EQ(source.jobs[0].encoding, MeshEncoding::kRaw);
}

// Levels of detail: the jobs and the chunks carry each cover chunk's coarser mask, and a
// held chunk is skipped only with its key, mask and hash.
TEST(RequestHandlerLod, CoverChunksCarryTheirMasksAndHeldOnesNeedTheirMask) {
  p::WorldInfo world = TestWorld();
  world.lod_supported = true;
  const ServerConfig config = TestConfig();
  FakeSource source;
  FakeOutput out;
  FakeStrand strand;
  RequestHandler handler(config, world, 1, &source, &out, strand.poster(), nullptr);
  handler.OnMessage(p::Hello{});
  // A level-1 chunk and the eight level-0 chunks of the level-1 cell beside it on +x.
  p::RegionRequest r;
  r.request_id = 1;
  r.kind = p::RegionRequest::Kind::kNone;
  r.keys.push_back({0, 0, 0, 1});
  for (int i = 0; i < 8; ++i) r.keys.push_back({2 + (i & 1), (i >> 1) & 1, i >> 2});
  const Expected<std::vector<CoverChunk>> cover = CoverOfKeys(r.keys);
  ASSERT_TRUE(cover) << cover.error();
  std::map<ChunkKey, uint32_t> masks;
  for (const CoverChunk& c : *cover) masks[c.key] = c.coarser_mask;
  const ChunkKey beside(2, 0, 0);  // touches the level-1 chunk
  ASSERT_NE(masks[beside], 0u);
  r.held.push_back({beside, 100, masks[beside] ^ 1});            // same hash, another mask: sent
  r.held.push_back({{3, 1, 1}, 100, masks[ChunkKey(3, 1, 1)]});  // all three match: skipped
  handler.OnMessage(r);
  for (int round = 0; round < 20 && !source.jobs.empty(); ++round) {
    for (const ChunkJob& job : source.jobs) {
      EXPECT_EQ(job.coarser_mask, masks.at(job.key)) << job.key.ToString();
    }
    while (!source.jobs.empty()) source.Complete(0, 100);
    strand.Run();
  }
  const auto chunks = out.All<p::ChunkData>();
  ASSERT_EQ(chunks.size(), 8u);
  for (const p::ChunkData& c : chunks) {
    EXPECT_EQ(c.coarser_mask, masks.at(c.key)) << c.key.ToString();
    EXPECT_NE(c.key, ChunkKey(3, 1, 1));
  }
  const auto done = out.All<p::RegionComplete>();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].chunks_total, 9u);
  EXPECT_EQ(done[0].chunks_skipped, 1u);
}

}  // namespace
}  // namespace cave
