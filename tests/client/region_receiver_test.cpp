// RegionReceiver on its own, fed decoded server messages by hand: it must accept a
// well-behaved stream and name every way a server can get one region wrong.
#include "client/region_receiver.h"

#include <gtest/gtest.h>

#include "common/chunk/chunk_encoding.h"
#include "tests/client/receiver_fakes.h"

namespace cave::test {
namespace {

using Event = RegionReceiver::Event;

class RegionReceiverTest : public ::testing::Test {
 protected:
  RegionReceiverTest() {
    std::string error;
    auto r = RegionReceiver::Create(TwoChunkBox(1), world_, 1000, &error);
    EXPECT_TRUE(r) << error;
    receiver_.emplace(std::move(*r));
  }

  const p::WorldInfo world_ = FakeWorld();
  std::optional<RegionReceiver> receiver_;
};

TEST_F(RegionReceiverTest, ItsChunkSetIsTheServersNearestFirst) {
  ASSERT_EQ(receiver_->keys().size(), 2u);
  // Focus = the box centre, between the two chunks: ties go to the lower key.
  EXPECT_EQ(receiver_->keys()[0], (ChunkKey{0, 0, 0}));
  EXPECT_EQ(receiver_->keys()[1], (ChunkKey{1, 0, 0}));
}

TEST_F(RegionReceiverTest, AcceptsAWellBehavedStream) {
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {1, 0, 0})).event, Event::kChunk);
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kChunk);
  EXPECT_FALSE(receiver_->ended());
  const auto o = receiver_->OnComplete({1, 2, 2, 0, false});
  EXPECT_EQ(o.event, Event::kComplete) << o.message;
  EXPECT_FALSE(o.violation());
  EXPECT_TRUE(receiver_->ended());
  EXPECT_TRUE(receiver_->Missing().empty());
}

TEST_F(RegionReceiverTest, NamesAChunkOutsideTheRegion) {
  const auto o = receiver_->OnChunk(FakeChunk(world_, 1, {2, 0, 0}));
  EXPECT_EQ(o.event, Event::kNotInRegion);
  EXPECT_TRUE(o.violation());
  EXPECT_NE(o.message.find("(2, 0, 0)"), std::string::npos) << o.message;
}

TEST_F(RegionReceiverTest, NamesADuplicate) {
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kChunk);
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kDuplicate);
}

TEST_F(RegionReceiverTest, NamesAWrongHash) {
  p::ChunkData c = FakeChunk(world_, 1, {0, 0, 0});
  c.hash ^= 1;
  const auto o = receiver_->OnChunk(c);
  EXPECT_EQ(o.event, Event::kBadChunk);
  EXPECT_EQ(o.kind, "hash");
  // A chunk that failed is missing at the end.
  EXPECT_EQ(receiver_->Missing().size(), 2u);
}

TEST_F(RegionReceiverTest, CompleteMustAgreeWithWhatArrived) {
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kChunk);
  // Claims 2 sent, 1 arrived.
  const auto o = receiver_->OnComplete({1, 2, 2, 0, false});
  EXPECT_EQ(o.event, Event::kMismatch);
  EXPECT_TRUE(o.violation());
  EXPECT_TRUE(receiver_->ended());
}

TEST_F(RegionReceiverTest, SkippedChunksMustHaveBeenHeld) {
  // Nothing was held: a "skipped" chunk is a lie.
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kChunk);
  EXPECT_EQ(receiver_->OnComplete({1, 2, 1, 1, false}).event, Event::kMismatch);
  // With one held entry in the region it is fine.
  p::RegionRequest held = TwoChunkBox(2);
  held.held.push_back({{1, 0, 0}, 99});
  std::string error;
  auto r = RegionReceiver::Create(held, world_, 1000, &error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(r->OnChunk(FakeChunk(world_, 2, {0, 0, 0})).event, Event::kChunk);
  EXPECT_EQ(r->OnComplete({2, 2, 1, 1, false}).event, Event::kComplete);
}

TEST_F(RegionReceiverTest, CancelledAndErrorsEndTheRequest) {
  EXPECT_EQ(receiver_->OnComplete({1, 2, 0, 0, true}).event, Event::kCancelled);
  EXPECT_TRUE(receiver_->ended());
  // Anything after the end is late.
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kLate);
  EXPECT_EQ(receiver_->OnComplete({1, 2, 0, 0, true}).event, Event::kLate);

  std::string error;
  auto r = RegionReceiver::Create(TwoChunkBox(3), world_, 1000, &error);
  ASSERT_TRUE(r);
  const p::Error dup{3, p::ErrorCode::kDuplicateRequest, "open", false, p::ErrorScope::kMessage};
  EXPECT_EQ(r->OnError(dup).event, Event::kIgnored);
  EXPECT_FALSE(r->ended());
  const p::Error internal{3, p::ErrorCode::kInternal, "gone", false, p::ErrorScope::kRequest};
  const auto o = r->OnError(internal);
  EXPECT_EQ(o.event, Event::kError);
  EXPECT_EQ(o.kind, "server_internal");
  EXPECT_TRUE(r->ended());
}

TEST_F(RegionReceiverTest, RefusesWhatTheServerWouldRefuse) {
  std::string error;
  p::RegionRequest bad = TwoChunkBox(4);
  bad.box_min.x = 1e9;  // inverted and out of reach
  EXPECT_FALSE(RegionReceiver::Create(bad, world_, 1000, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(RegionReceiver::Create(TwoChunkBox(5), world_, 1, &error));  // over the limit
}

}  // namespace
}  // namespace cave::test
