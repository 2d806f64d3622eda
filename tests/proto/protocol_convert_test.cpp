// The protocol conversion: encodings in the handshake and chunks, and the chunk frame
// head that lets the server send cached mesh bytes without copying them.
#include "proto/protocol_convert.h"

#include <gtest/gtest.h>

#include "proto/frame_codec.h"

namespace cave {
namespace {

namespace p = protocol;

TEST(ProtocolConvert, EncodingsRoundTripThroughHelloAndWorldInfo) {
  p::Hello hello{p::kProtocolVersion, "c", {MeshEncoding::kMeshopt, MeshEncoding::kRaw}};
  const auto back = ParseClientMessage(SerializeClientMessage(hello));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(std::get<p::Hello>(*back).encodings, hello.encodings);

  p::WorldInfo info;
  info.encodings = {MeshEncoding::kRaw, static_cast<MeshEncoding>(77)};
  const auto parsed = ParseServerMessage(SerializeServerMessage(info));
  ASSERT_TRUE(parsed) << parsed.error();
  EXPECT_EQ(std::get<p::WorldInfo>(*parsed).encodings, info.encodings);  // unknown kept
}

TEST(ProtocolConvert, AHelloListsAtMostSixteenEncodings) {
  p::Hello hello;
  hello.encodings.assign(1000, MeshEncoding::kMeshopt);
  const auto back = ParseClientMessage(SerializeClientMessage(hello));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(std::get<p::Hello>(*back).encodings.size(), 16u);
}

TEST(ProtocolConvert, ChunksCarryTheirEncoding) {
  p::ChunkData chunk{3, {1, -2, 3}, 0x1234, false, std::string("CVMZ..."), MeshEncoding::kMeshopt};
  const auto back = ParseServerMessage(SerializeServerMessage(chunk));
  ASSERT_TRUE(back) << back.error();
  const auto& c = std::get<p::ChunkData>(*back);
  EXPECT_EQ(c.encoding, MeshEncoding::kMeshopt);
  EXPECT_EQ(c.mesh, "CVMZ...");
  chunk.encoding = static_cast<MeshEncoding>(5);
  EXPECT_FALSE(ParseServerMessage(SerializeServerMessage(chunk)));
}

TEST(ProtocolConvert, ChunkFrameHeadPlusMeshIsTheWholeFrame) {
  for (size_t mesh_size :
       {size_t{0}, size_t{1}, size_t{127}, size_t{128}, size_t{20000}, size_t{3} << 20}) {
    for (MeshEncoding e : {MeshEncoding::kRaw, MeshEncoding::kMeshopt}) {
      p::ChunkData chunk{4000000000u,
                         {-7, 0, 1 << 20},
                         ~uint64_t{0},
                         mesh_size == 0,
                         std::string(mesh_size, 'm'),
                         e};
      std::string whole;
      AppendFrame(SerializeServerMessage(chunk), &whole);
      EXPECT_EQ(SerializeChunkFrameHead(chunk) + chunk.mesh.str(), whole) << mesh_size;
    }
  }
}

// Levels of detail on the wire: levels, masks, the policy and the explicit keys survive a
// round trip; out-of-range values are bounded (requests) or refused (chunks).

TEST(ProtocolConvert, RegionRequestLevelsMasksPolicyAndKeysRoundTrip) {
  p::RegionRequest r;
  r.request_id = 9;
  r.kind = p::RegionRequest::Kind::kNone;
  r.focus = glm::dvec3(1, 2, 3);
  r.held = {{{1, 2, 3, 4}, 0xabc, 0x2aaaaaa}, {{-5, 0, 7, 0}, 1, 0}};
  r.lod = std::vector<double>{16, 48.5, 200};
  r.keys = {{0, 0, 0, 0}, {-3, 1, 2, 8}};
  const auto back = ParseClientMessage(SerializeClientMessage(r));
  ASSERT_TRUE(back) << back.error();
  const auto& b = std::get<p::RegionRequest>(*back);
  EXPECT_EQ(b.kind, p::RegionRequest::Kind::kNone);
  ASSERT_EQ(b.held.size(), 2u);
  EXPECT_EQ(b.held[0].key, (ChunkKey{1, 2, 3, 4}));
  EXPECT_EQ(b.held[0].hash, 0xabcu);
  EXPECT_EQ(b.held[0].coarser_mask, 0x2aaaaaau);
  EXPECT_EQ(b.held[1].key, (ChunkKey{-5, 0, 7, 0}));
  ASSERT_TRUE(b.lod);
  EXPECT_EQ(*b.lod, (std::vector<double>{16, 48.5, 200}));
  EXPECT_EQ(b.keys, r.keys);

  // Without a policy there is none (an empty policy is still a policy).
  r.lod.reset();
  const auto none = ParseClientMessage(SerializeClientMessage(r));
  ASSERT_TRUE(none);
  EXPECT_FALSE(std::get<p::RegionRequest>(*none).lod);
  r.lod = std::vector<double>{};
  const auto empty = ParseClientMessage(SerializeClientMessage(r));
  ASSERT_TRUE(empty);
  ASSERT_TRUE(std::get<p::RegionRequest>(*empty).lod);
  EXPECT_TRUE(std::get<p::RegionRequest>(*empty).lod->empty());
}

TEST(ProtocolConvert, RequestLevelsAboveTheMaximumReadAsOneAboveAndLongPoliciesAreBounded) {
  p::RegionRequest r;
  r.request_id = 1;
  r.keys = {{0, 0, 0, kMaxLevel}, {0, 0, 0, kMaxLevel + 1}, {0, 0, 0, 1000}, {0, 0, 0, -1}};
  r.held = {{{0, 0, 0, 77}, 5, ~0u}};
  r.lod = std::vector<double>(1000, 1.0);
  const auto back = ParseClientMessage(SerializeClientMessage(r));
  ASSERT_TRUE(back) << back.error();
  const auto& b = std::get<p::RegionRequest>(*back);
  ASSERT_EQ(b.keys.size(), 4u);
  EXPECT_EQ(b.keys[0].level, kMaxLevel);
  EXPECT_EQ(b.keys[1].level, kMaxLevel + 1);
  EXPECT_EQ(b.keys[2].level, kMaxLevel + 1);  // never wraps to a valid level
  EXPECT_EQ(b.keys[3].level, kMaxLevel + 1);
  EXPECT_EQ(b.held[0].key.level, kMaxLevel + 1);
  EXPECT_EQ(b.held[0].coarser_mask, ~0u);  // kept: the request's checks refuse it
  ASSERT_TRUE(b.lod);
  EXPECT_EQ(b.lod->size(), static_cast<size_t>(kMaxLevel + 1));  // still too many
}

TEST(ProtocolConvert, ChunksCarryLevelAndMaskAndBothFramePathsAgree) {
  for (uint32_t mask : {0u, 1u, 0x1000u, kAllNeighbours}) {
    p::ChunkData chunk{7,   {3, -4, 5, 2}, 0x55, false, std::string(300, 'q'), MeshEncoding::kRaw,
                       mask};
    const std::string message = SerializeServerMessage(chunk);
    const auto back = ParseServerMessage(message);
    ASSERT_TRUE(back) << back.error();
    const auto& c = std::get<p::ChunkData>(*back);
    EXPECT_EQ(c.key, (ChunkKey{3, -4, 5, 2}));
    EXPECT_EQ(c.coarser_mask, mask);
    EXPECT_EQ(c.mesh, chunk.mesh);
    EXPECT_EQ(c.hash, 0x55u);
    std::string whole;
    AppendFrame(message, &whole);
    EXPECT_EQ(SerializeChunkFrameHead(chunk) + chunk.mesh.str(), whole) << mask;
  }
}

TEST(ProtocolConvert, LevelZeroChunkFramesAreUnchangedByTheNewFields) {
  // Level 0 and mask 0 are protobuf defaults, left out: the message is the one a build
  // without levels wrote (the bytes written out by protobuf's encoding rules).
  p::ChunkData chunk{1,     {1, 2, 3},         0x0102030405060708ull,
                     false, std::string("ab"), MeshEncoding::kRaw};
  const std::string expected(
      "\x12\x19\x08\x01\x12\x06\x08\x02\x10\x04\x18\x06\x19\x08\x07\x06\x05\x04\x03\x02\x01"
      "\x28\x01\x32\x02"
      "ab",
      27);
  EXPECT_EQ(SerializeServerMessage(chunk), expected);
}

TEST(ProtocolConvert, ChunksWithABadLevelOrMaskAreRefused) {
  p::ChunkData chunk{
      7, {0, 0, 0, kMaxLevel}, 1, true, std::string(), MeshEncoding::kRaw, kAllNeighbours};
  EXPECT_TRUE(ParseServerMessage(SerializeServerMessage(chunk)));
  chunk.key.level = kMaxLevel + 1;
  const auto level = ParseServerMessage(SerializeServerMessage(chunk));
  ASSERT_FALSE(level);
  EXPECT_NE(level.error().find("level"), std::string::npos) << level.error();
  chunk.key.level = 0;
  chunk.coarser_mask = kAllNeighbours + 1;
  const auto mask = ParseServerMessage(SerializeServerMessage(chunk));
  ASSERT_FALSE(mask);
  EXPECT_NE(mask.error().find("mask"), std::string::npos) << mask.error();
}

TEST(ProtocolConvert, WorldInfoSaysWhetherTheWorldServesLevels) {
  p::WorldInfo info;
  for (bool lod : {false, true}) {
    info.lod_supported = lod;
    const auto back = ParseServerMessage(SerializeServerMessage(info));
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(std::get<p::WorldInfo>(*back).lod_supported, lod);
  }
}

}  // namespace
}  // namespace cave
