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

}  // namespace
}  // namespace cave
