// Replay manifests (client/replay_manifest.h): JSON round trip with bit-identical
// doubles, malformed input refused with a reason, and the comparisons name the first
// difference.
#include "client/replay_manifest.h"

#include <gtest/gtest.h>

#include "tests/common/base/failure_reason.h"

namespace cave {
namespace {

namespace p = protocol;

ReplayManifest Sample() {
  ReplayManifest m;
  m.world.world_name = "test";
  m.world.seed = 42;
  m.world.generator_version = 2;
  m.world.voxel_size = 0.5;
  m.world.chunk_size = 32;
  m.world.bounds_min = {-1.0 / 3, -2, -3};
  m.world.bounds_max = {1, 2, 0.1 + 0.2};
  m.world.spawn = {21.06908062566447, 99.34480627010471, -189.50701233589461};
  m.pattern = "walk";
  m.pattern_seed = 9;
  m.radius = 24;
  ReplayManifest::Request sphere;
  sphere.region.kind = p::RegionRequest::Kind::kSphere;
  sphere.region.centre = m.world.spawn;
  sphere.region.radius = 23.999999999999996;
  sphere.region.focus = m.world.spawn;
  sphere.chunks = {{{-1, 5, -13}, 0xac8b3409f8effec1ull}, {{0, 0, 0}, 0}};
  ReplayManifest::Request box;
  box.region.kind = p::RegionRequest::Kind::kBox;
  box.region.box_min = {0, 0, 0};
  box.region.box_max = {1e-300, 5, 6};
  m.requests = {sphere, box};
  return m;
}

TEST(ReplayManifestTest, RoundTripsExactly) {
  const ReplayManifest m = Sample();
  const Expected<ReplayManifest> back = ManifestFromJson(ManifestToJson(m));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->world.world_name, "test");
  EXPECT_EQ(back->world.bounds_min, m.world.bounds_min);
  EXPECT_EQ(back->world.bounds_max, m.world.bounds_max);
  EXPECT_EQ(back->world.spawn, m.world.spawn);
  EXPECT_EQ(testing::FailureReason(CompareWorld(m.world, back->world)), "");
  ASSERT_EQ(back->requests.size(), 2u);
  EXPECT_EQ(back->requests[0].region.radius, m.requests[0].region.radius);
  EXPECT_EQ(back->requests[0].region.focus, m.requests[0].region.focus);
  EXPECT_EQ(back->requests[0].chunks, m.requests[0].chunks);
  EXPECT_EQ(back->requests[1].region.kind, p::RegionRequest::Kind::kBox);
  EXPECT_EQ(back->requests[1].region.box_max, m.requests[1].region.box_max);
  EXPECT_FALSE(back->requests[1].region.focus);
  EXPECT_EQ(ManifestToJson(*back), ManifestToJson(m));
}

// A level-of-detail session: the policy per request and in recorded_with, chunk keys with
// levels ("x,y,z@l"); a bad level is refused.
TEST(ReplayManifestTest, LevelOfDetailRequestsRoundTrip) {
  ReplayManifest m = Sample();
  m.lod = std::vector<double>{32, 64.5};
  m.requests[0].region.lod = m.lod;
  m.requests[0].chunks[ChunkKey(-1, 2, -7, 1)] = 0x1234;
  m.requests[0].chunks[ChunkKey(0, 1, -4, 2)] = 0x5678;
  const std::string text = ManifestToJson(m);
  EXPECT_NE(text.find("\"-1,2,-7@1\""), std::string::npos) << text;
  const Expected<ReplayManifest> back = ManifestFromJson(text);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->lod, m.lod);
  EXPECT_EQ(back->requests[0].region.lod, m.lod);
  EXPECT_FALSE(back->requests[1].region.lod);
  EXPECT_EQ(back->requests[0].chunks, m.requests[0].chunks);
  EXPECT_EQ(ManifestToJson(*back), text);
  for (const char* bad : {"\"-1,2,-7@9\"", "\"-1,2,-7@0\"", "\"-1,2,-7@\"", "\"-1,2@1\""}) {
    std::string t = text;
    t.replace(t.find("\"-1,2,-7@1\""), std::string("\"-1,2,-7@1\"").size(), bad);
    EXPECT_FALSE(ManifestFromJson(t)) << bad;
  }
}

TEST(ReplayManifestTest, MalformedManifestsAreRefusedWithAReason) {
  const std::string good = ManifestToJson(Sample());
  auto refuse = [&](std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const Expected<ReplayManifest> refused = ManifestFromJson(text);
    EXPECT_FALSE(refused) << from;
    return testing::FailureReason(refused);
  };
  EXPECT_NE(refuse(good, "\"-1,5,-13\"", "\"-1,5\"").find("bad chunk key"), std::string::npos);
  EXPECT_NE(refuse(good, "\"ac8b3409f8effec1\"", "\"ac8b\"").find("16 hex digits"),
            std::string::npos);
  EXPECT_NE(refuse(good, "\"sphere\"", "\"cone\"").find("kind"), std::string::npos);
  EXPECT_NE(refuse(good, "cave-replay-manifest", "other").find("not a"), std::string::npos);
  EXPECT_NE(refuse(good, "\"seed\": 42", "\"seed\": \"x\"").find("world.seed"), std::string::npos);
  EXPECT_FALSE(ManifestFromJson("{"));
}

TEST(ReplayManifestTest, CompareChunksNamesTheFirstDifference) {
  const std::map<ChunkKey, uint64_t> e = {{{0, 0, 0}, 1}, {{0, 0, 1}, 2}, {{0, 1, 0}, 3}};
  EXPECT_EQ(testing::FailureReason(CompareChunks(e, e)), "");
  auto a = e;
  a[{0, 0, 1}] = 7;
  EXPECT_EQ(testing::FailureReason(CompareChunks(e, a)),
            "chunk (0, 0, 1): hash 0000000000000007, the manifest says 0000000000000002");
  a = e;
  a.erase({0, 0, 0});
  EXPECT_EQ(testing::FailureReason(CompareChunks(e, a)),
            "chunk (0, 0, 0): missing (the manifest has 0000000000000001)");
  a = e;
  a[{-1, 0, 0}] = 5;
  EXPECT_EQ(testing::FailureReason(CompareChunks(e, a)),
            "chunk (-1, 0, 0): received but not in the manifest");
}

TEST(ReplayManifestTest, CompareWorldNamesWhatDiffers) {
  const p::WorldInfo w = Sample().world;
  p::WorldInfo other = w;
  other.generator_version = 3;
  EXPECT_EQ(testing::FailureReason(CompareWorld(w, other)),
            "generator version: the server has 3, the manifest 2");
  other = w;
  other.seed = 1;
  EXPECT_EQ(testing::FailureReason(CompareWorld(w, other)),
            "world seed: the server has 1, the manifest 42");
  other = w;
  other.world_name = "renamed";  // the name is not part of the output
  EXPECT_EQ(testing::FailureReason(CompareWorld(w, other)), "");
}

}  // namespace
}  // namespace cave
