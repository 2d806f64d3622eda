// Level-of-detail requests from a raw protobuf client (no code shared with client/): a
// key of a level beyond the octree's and a LOD request to a world that cannot serve
// levels each get BAD_REGION for that request, and the connection goes on.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/client/server_process.h"
#include "tests/lifecycle/lifecycle_fixture.h"
#include "tests/lifecycle/raw_connection.h"

namespace cave::test {
namespace {

// The next message that is not a chunk (the answer to a request that should fail at once).
pb::ServerMessage NextAnswer(RawConnection* c) {
  pb::ServerMessage m;
  EXPECT_EQ(c->Receive(&m, kReceiveTimeout), RawConnection::Status::kOk);
  return m;
}

// A ping answered proves the connection is still open and served.
void ExpectStillServed(RawConnection* c) {
  ASSERT_TRUE(c->Send(PingMessage(99), kReceiveTimeout));
  const pb::ServerMessage pong = NextAnswer(c);
  ASSERT_TRUE(pong.has_pong()) << pong.ShortDebugString();
  EXPECT_EQ(pong.pong().nonce(), 99u);
}

void ExpectBadRegion(const pb::ServerMessage& m, uint32_t id, const std::string& says) {
  ASSERT_TRUE(m.has_error()) << m.ShortDebugString();
  EXPECT_EQ(m.error().code(), pb::ERROR_CODE_BAD_REGION);
  EXPECT_EQ(m.error().request_id(), id);
  EXPECT_EQ(m.error().scope(), pb::ERROR_SCOPE_REQUEST);
  EXPECT_FALSE(m.error().fatal());
  EXPECT_NE(m.error().message().find(says), std::string::npos) << m.error().message();
}

TEST(LodRequestTest, AKeyOfABadLevelIsABadRegion) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1", "--config", WriteConfig()}, &error)) << error;
  RawConnection c;
  pb::WorldInfo info;
  ASSERT_TRUE(Handshake(&c, server.port(), &info, &error)) << error;
  ASSERT_TRUE(info.lod_supported());  // the default world serves levels

  // The explicit form with one key of level 9 (the octree has levels 0..8), and one of a
  // level that would wrap a 32-bit int.
  for (uint32_t level : {9u, 0xffffffffu}) {
    pb::ClientMessage m;
    pb::RegionRequest* r = m.mutable_region();
    r->set_request_id(level == 9 ? 5 : 6);
    pb::ChunkKey* k = r->add_keys();
    k->set_level(level);
    ASSERT_TRUE(c.Send(m, kReceiveTimeout));
    ExpectBadRegion(NextAnswer(&c), r->request_id(), "level above 8");
  }
  // A held entry of a bad level in a plain request, and one with a mask past 26 bits.
  {
    pb::ClientMessage m = BoxMessage(7, ToVec(info.spawn()), ToVec(info.spawn()));
    m.mutable_region()->add_held()->mutable_key()->set_level(12);
    ASSERT_TRUE(c.Send(m, kReceiveTimeout));
    ExpectBadRegion(NextAnswer(&c), 7, "level above 8");
    m.mutable_region()->mutable_held(0)->mutable_key()->set_level(0);
    m.mutable_region()->mutable_held(0)->set_coarser_mask(1u << 26);
    ASSERT_TRUE(c.Send(m, kReceiveTimeout));
    ExpectBadRegion(NextAnswer(&c), 7, "coarser mask");
  }
  ExpectStillServed(&c);
}

TEST(LodRequestTest, AWorldWithoutLevelsRefusesLodRequests) {
  // 8-voxel chunks are too small for the coarse band (coarse_band.h, LodSupported).
  const std::string world = TestFile("world.textproto");
  {
    std::ofstream f(world);
    f << "name: \"small chunks\"\nseed: 3\nchunk_size: 8\n"
         "primitives { sphere { center { x: 0 y: 0 z: 0 } radius: 6 } chamber: true }\n";
  }
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1", "--world", world, "--config", WriteConfig()}, &error))
      << error;
  RawConnection c;
  pb::WorldInfo info;
  ASSERT_TRUE(Handshake(&c, server.port(), &info, &error)) << error;
  EXPECT_FALSE(info.lod_supported());

  pb::ClientMessage lod = SphereMessage(3, glm::dvec3(0), 4);
  lod.mutable_region()->mutable_lod()->add_level_start(10);
  ASSERT_TRUE(c.Send(lod, kReceiveTimeout));
  ExpectBadRegion(NextAnswer(&c), 3, "does not serve levels of detail");

  // The same sphere without the policy is served: chunks, then RegionComplete.
  ASSERT_TRUE(c.Send(SphereMessage(4, glm::dvec3(0), 4), kReceiveTimeout));
  for (pb::ServerMessage m;;) {
    ASSERT_EQ(c.Receive(&m, kReceiveTimeout), RawConnection::Status::kOk);
    ASSERT_FALSE(m.has_error()) << m.ShortDebugString();
    if (m.has_chunk()) {
      EXPECT_EQ(m.chunk().key().level(), 0u);
      EXPECT_EQ(m.chunk().coarser_mask(), 0u);
    }
    if (m.has_complete()) {
      EXPECT_GT(m.complete().chunks_sent(), 0u);
      break;
    }
  }
}

}  // namespace
}  // namespace cave::test
