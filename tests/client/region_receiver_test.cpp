// RegionReceiver on its own, fed decoded server messages by hand: it must accept a
// well-behaved stream and name every way a server can get one region wrong.
#include "client/region_receiver.h"

#include <gtest/gtest.h>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_encoding.h"
#include "tests/client/receiver_fakes.h"

namespace cave::test {
namespace {

using Event = RegionReceiver::Event;

class RegionReceiverTest : public ::testing::Test {
 protected:
  RegionReceiverTest() {
    auto r = RegionReceiver::Create(TwoChunkBox(1), world_, 1000);
    EXPECT_TRUE(r) << r.error();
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

// A chunk of (0, 0, 0) with a surface (a quad), in the meshopt encoding.
p::ChunkData MeshoptChunk(const p::WorldInfo& world) {
  ChunkMesh m;
  m.key = {0, 0, 0};
  m.chunk_size = static_cast<int>(world.chunk_size);
  m.positions = {{0, 0, 0}, {1024, 0, 0}, {1024, 1024, 0}, {0, 1024, 0}};
  m.normals = {0x7fff0000u, 0x7fff0001u, 0x7ffe0000u, 0x7fff0002u};
  m.copies = {0, 0, 0, 0};
  m.border = {1, 0, 0, 1};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  CanonicalizeOrder(&m);
  const std::string canonical = EncodeChunk(m, world.generator_version);
  p::ChunkData c;
  c.request_id = 1;
  c.key = m.key;
  c.mesh = EncodeMesh(canonical, MeshEncoding::kMeshopt);
  c.encoding = MeshEncoding::kMeshopt;
  c.hash = HashBytes(canonical);
  return c;
}

TEST_F(RegionReceiverTest, AcceptsAMeshoptChunkCheckedAfterDecoding) {
  ChunkMesh decoded;
  ChunkCheckInfo info;
  const auto o = receiver_->OnChunk(MeshoptChunk(world_), &decoded, &info);
  EXPECT_EQ(o.event, Event::kChunk) << o.message;
  EXPECT_EQ(decoded.triangles.size(), 2u);
  EXPECT_EQ(info.triangles, 2u);
  EXPECT_GT(info.canonical_bytes, MeshoptChunk(world_).mesh.size() / 2);
}

TEST(RegionReceiverMeshopt, EveryTruncatedOrFlippedPayloadIsACleanBadChunk) {
  const p::WorldInfo world = FakeWorld();
  const p::ChunkData good = MeshoptChunk(world);
  const std::string canonical = *DecodeMesh(good.mesh.str(), MeshEncoding::kMeshopt);
  size_t accepted = 0;
  for (size_t n = 0; n < good.mesh.size(); ++n) {
    auto r = RegionReceiver::Create(TwoChunkBox(1), world, 1000);
    ASSERT_TRUE(r) << r.error();
    p::ChunkData bad = good;
    bad.mesh = good.mesh.str().substr(0, n);
    const auto o = r->OnChunk(bad);
    EXPECT_EQ(o.event, Event::kBadChunk) << n;
    EXPECT_EQ(o.kind, "decode") << n << ": " << o.message;
    // One flipped bit anywhere: refused by the decoder or by the hash, or (a bit zstd
    // ignores, such as its frame header's unused one) the very same chunk.
    std::string flipped = good.mesh.str();
    flipped[n] ^= 0x10;
    bad.mesh = flipped;
    auto r2 = RegionReceiver::Create(TwoChunkBox(1), world, 1000);
    ASSERT_TRUE(r2) << r2.error();
    ChunkMesh decoded;
    const auto o2 = r2->OnChunk(bad, &decoded);
    if (o2.event == Event::kChunk) {
      ++accepted;
      EXPECT_EQ(EncodeChunk(decoded, world.generator_version), canonical) << "bit flip at " << n;
    } else {
      EXPECT_EQ(o2.event, Event::kBadChunk) << "bit flip at " << n;
    }
  }
  EXPECT_LE(accepted, 2u);  // only bits without meaning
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
  auto r = RegionReceiver::Create(held, world_, 1000);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->OnChunk(FakeChunk(world_, 2, {0, 0, 0})).event, Event::kChunk);
  EXPECT_EQ(r->OnComplete({2, 2, 1, 1, false}).event, Event::kComplete);
}

TEST_F(RegionReceiverTest, CancelledAndErrorsEndTheRequest) {
  EXPECT_EQ(receiver_->OnComplete({1, 2, 0, 0, true}).event, Event::kCancelled);
  EXPECT_TRUE(receiver_->ended());
  // Anything after the end is late.
  EXPECT_EQ(receiver_->OnChunk(FakeChunk(world_, 1, {0, 0, 0})).event, Event::kLate);
  EXPECT_EQ(receiver_->OnComplete({1, 2, 0, 0, true}).event, Event::kLate);

  auto r = RegionReceiver::Create(TwoChunkBox(3), world_, 1000);
  ASSERT_TRUE(r) << r.error();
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
  p::RegionRequest bad = TwoChunkBox(4);
  bad.box_min.x = 1e9;  // inverted and out of reach
  const auto refused = RegionReceiver::Create(bad, world_, 1000);
  ASSERT_FALSE(refused);
  EXPECT_FALSE(refused.error().empty());
  EXPECT_FALSE(RegionReceiver::Create(TwoChunkBox(5), world_, 1));  // over the limit
}

}  // namespace
}  // namespace cave::test
