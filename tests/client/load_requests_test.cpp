// LoadRequests driven through every interleaving of a walking client's move (Cancel of
// the open request, a new request) with the server's chunks, RegionComplete and the
// UNKNOWN_REQUEST that answers a Cancel which crossed its RegionComplete. Whatever the
// order, each request ends exactly once and nothing a correct server does is counted as
// a problem; what a broken server does is.
#include "client/load_requests.h"

#include <vector>

#include <gtest/gtest.h>

#include "tests/client/receiver_fakes.h"

namespace cave::test {
namespace {

using Kind = LoadRequests::Event::Kind;

RegionReceiver Receiver(uint32_t id) {
  auto r = RegionReceiver::Create(TwoChunkBox(id), FakeWorld(), 1000);
  EXPECT_TRUE(r) << r.error();
  return std::move(*r);
}

void ExpectBalanced(const LoadRequests& r) {
  const LoadTally& t = r.tally();
  EXPECT_EQ(t.requests, t.completed + t.cancelled + t.failed + t.abandoned + r.open());
}

// The server's side of request 1 (two chunks) when the client's Cancel reaches it after
// it has sent `before_cancel` chunks (0..2), or after it completed (3): the messages it
// sends for request 1, in order.
std::vector<p::ServerMessage> ServerSide(const p::WorldInfo& w, int before_cancel) {
  std::vector<p::ServerMessage> out;
  const ChunkKey keys[2] = {{0, 0, 0}, {1, 0, 0}};
  const int sent = before_cancel < 3 ? before_cancel : 2;
  for (int i = 0; i < sent; ++i) out.push_back(FakeChunk(w, 1, keys[i]));
  if (before_cancel < 3) {
    out.push_back(p::RegionComplete{1, 2, static_cast<uint32_t>(sent), 0, true});
  } else {
    out.push_back(p::RegionComplete{1, 2, 2, 0, false});
    out.push_back(p::Error{1, p::ErrorCode::kUnknownRequest, "no open request has this id", false,
                           p::ErrorScope::kMessage});
  }
  return out;
}

TEST(LoadRequestsTest, EveryInterleavingOfMoveCancelChunksAndCompleteCountsEachRequestOnce) {
  const p::WorldInfo w = FakeWorld();
  int scenarios = 0;
  for (int server_cancel_at = 0; server_cancel_at <= 3; ++server_cancel_at) {
    const std::vector<p::ServerMessage> stream = ServerSide(w, server_cancel_at);
    // The client moves (cancels request 1, sends request 2) after receiving `moved`
    // messages; the server can only have seen the Cancel after that many were sent.
    for (int moved = 0; moved <= server_cancel_at && moved <= 2; ++moved) {
      // Request 2's chunks and Complete interleave with request 1's tail at `mix`.
      for (size_t mix = static_cast<size_t>(moved); mix <= stream.size(); ++mix) {
        SCOPED_TRACE("cancel seen after " + std::to_string(server_cancel_at) + ", moved after " +
                     std::to_string(moved) + ", request 2 from message " + std::to_string(mix));
        ++scenarios;
        LoadRequests r;
        r.Sent(Receiver(1), LoadRequests::Clock::now());
        auto deliver = [&](const p::ServerMessage& m) {
          const LoadRequests::Event e = r.OnMessage(m);
          EXPECT_NE(e.kind, Kind::kProblem) << e.message;
          EXPECT_NE(e.kind, Kind::kDrop) << e.message;
          ExpectBalanced(r);
        };
        for (size_t i = 0; i < stream.size(); ++i) {
          if (static_cast<int>(i) == moved) {
            EXPECT_EQ(r.CancelAll(), std::vector<uint32_t>{1});
            r.Sent(Receiver(2), LoadRequests::Clock::now());
          }
          if (i == mix) {
            deliver(FakeChunk(w, 2, {1, 0, 0}));
            deliver(FakeChunk(w, 2, {0, 0, 0}));
            deliver(p::RegionComplete{2, 2, 2, 0, false});
          }
          deliver(stream[i]);
        }
        if (mix == stream.size()) {
          deliver(FakeChunk(w, 2, {0, 0, 0}));
          deliver(FakeChunk(w, 2, {1, 0, 0}));
          deliver(p::RegionComplete{2, 2, 2, 0, false});
        }
        const LoadTally& t = r.tally();
        EXPECT_EQ(t.requests, 2u);
        EXPECT_EQ(r.open(), 0u);
        EXPECT_EQ(t.failed, 0u);
        // Request 1 completed only if the server saw the Cancel after completing it.
        EXPECT_EQ(t.cancelled, server_cancel_at < 3 ? 1u : 0u);
        EXPECT_EQ(t.completed, server_cancel_at < 3 ? 1u : 2u);
      }
    }
  }
  EXPECT_GT(scenarios, 20);
}

TEST(LoadRequestsTest, OpenRequestsAreAbandonedWhenTheConnectionEnds) {
  LoadRequests r;
  r.Sent(Receiver(1), LoadRequests::Clock::now());
  r.Sent(Receiver(2), LoadRequests::Clock::now());
  EXPECT_EQ(r.CancelAll().size(), 2u);
  EXPECT_TRUE(r.CancelAll().empty());  // each is cancelled once
  r.Abandon();
  EXPECT_EQ(r.tally().abandoned, 2u);
  EXPECT_EQ(r.open(), 0u);
  ExpectBalanced(r);
}

TEST(LoadRequestsTest, ABrokenServerIsCaught) {
  const p::WorldInfo w = FakeWorld();
  LoadRequests r;
  r.Sent(Receiver(1), LoadRequests::Clock::now());
  // A chunk for a request never sent.
  LoadRequests::Event e = r.OnMessage(FakeChunk(w, 9, {0, 0, 0}));
  EXPECT_EQ(e.kind, Kind::kProblem);
  EXPECT_TRUE(e.violation);
  // UNKNOWN_REQUEST although no Cancel crossed anything.
  e = r.OnMessage(p::Error{7, p::ErrorCode::kUnknownRequest, "?", false, p::ErrorScope::kMessage});
  EXPECT_EQ(e.kind, Kind::kProblem);
  // A Complete that claims more than arrived ends the request as failed.
  e = r.OnMessage(p::RegionComplete{1, 2, 2, 0, false});
  EXPECT_EQ(e.kind, Kind::kProblem);
  EXPECT_TRUE(e.violation);
  EXPECT_EQ(r.tally().failed, 1u);
  // A second Complete for it: the request is not open any more.
  e = r.OnMessage(p::RegionComplete{1, 2, 0, 0, true});
  EXPECT_EQ(e.kind, Kind::kProblem);
  ExpectBalanced(r);
  // A fatal error drops the connection and abandons what is open.
  r.Sent(Receiver(3), LoadRequests::Clock::now());
  e = r.OnMessage(p::Error{0, p::ErrorCode::kTimeout, "idle", true, p::ErrorScope::kConnection});
  EXPECT_EQ(e.kind, Kind::kDrop);
  EXPECT_EQ(r.tally().abandoned, 1u);
  ExpectBalanced(r);
}

TEST(LoadRequestsTest, ARequestScopedErrorEndsTheRequestAsFailed) {
  LoadRequests r;
  r.Sent(Receiver(1), LoadRequests::Clock::now());
  const LoadRequests::Event e = r.OnMessage(
      p::Error{1, p::ErrorCode::kInternal, "abandoned", false, p::ErrorScope::kRequest});
  EXPECT_EQ(e.kind, Kind::kProblem);
  EXPECT_FALSE(e.violation);
  EXPECT_EQ(r.tally().failed, 1u);
  EXPECT_EQ(r.open(), 0u);
}

}  // namespace
}  // namespace cave::test
