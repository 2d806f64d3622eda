// Levels of detail end to end against the real cave-server: `cave-client fetch --lod`
// of the default world around spawn gets a cover of several levels that welds seamless
// and equals `generate --lod` chunk by chunk, and held cover chunks are skipped only with
// their coarser mask.
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "client/region_receiver.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"
#include "tests/common/base/failure_reason.h"

namespace cave::test {
namespace {

// The box around spawn the tests cover: 6 x 4 x 6 level-0 chunks of the default world
// (16 m each) or so, with level 1 from 20 m and level 2 from 40 m.
constexpr double kHalfWidth = 48, kHalfHeight = 32;
const std::vector<double> kLevelStarts = {20, 40};

// A fresh server, and a connection to it that has said Hello (info_: its WorldInfo).
class FetchLodTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(server_.Start({"--threads", "2"}, &error)) << error;
    const std::optional<p::WorldInfo> info = ConnectAndHello(&client_, server_.port(), &error);
    ASSERT_TRUE(info) << error;
    info_ = *info;
  }
  glm::dvec3 Lo() const { return info_.spawn - glm::dvec3(kHalfWidth, kHalfHeight, kHalfWidth); }
  glm::dvec3 Hi() const { return info_.spawn + glm::dvec3(kHalfWidth, kHalfHeight, kHalfWidth); }
  // The client flags of the cover: --lod and a focus at the spawn.
  std::vector<std::string> LodFlags() const {
    return {"--lod", Num(kLevelStarts[0]) + "," + Num(kLevelStarts[1]), "--focus",
            Num(info_.spawn.x) + "," + Num(info_.spawn.y) + "," + Num(info_.spawn.z)};
  }
  ServerProcess server_;
  StreamClient client_;
  p::WorldInfo info_;
};

TEST_F(FetchLodTest, ACoverAroundSpawnIsSeamlessAndOfSeveralLevels) {
  ASSERT_TRUE(info_.lod_supported);
  client_.Close();
  const FetchRun f =
      RunFetch(server_.address(), Lo(), Hi(), "lod", LodFlags(), milliseconds(240000));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  ASSERT_TRUE(f.stats.is_object()) << f.err;
  EXPECT_TRUE(f.stats["ok"].get<bool>());
  EXPECT_TRUE(f.stats["seamless"].get<bool>());
  EXPECT_EQ(f.stats["interior_open_edges"], 0);
  EXPECT_EQ(f.stats["hash_failures"], 0);
  EXPECT_EQ(f.stats["chunks"], f.stats["chunks_expected"]);
  EXPECT_GT(f.stats["chunks_with_surface"].get<int>(), 0);
  ASSERT_TRUE(f.stats["levels"].is_object()) << f.stats.dump();
  EXPECT_GE(f.stats["levels"].size(), 2u) << f.stats["levels"].dump();
  EXPECT_TRUE(f.stats["levels"].contains("0")) << f.stats["levels"].dump();
}

TEST_F(FetchLodTest, AFetchedCoverEqualsTheOfflineGenerateChunkByChunk) {
  client_.Close();
  const glm::dvec3 lo = Lo(), hi = Hi();
  const std::vector<std::string> lod = LodFlags();
  const FetchRun fetch = RunFetch(server_.address(), lo, hi, "fetch", lod, milliseconds(240000));
  ASSERT_EQ(fetch.exit_code, 0) << fetch.err;

  const std::string gen_json = TestFile("generate.json");
  std::remove(gen_json.c_str());
  std::vector<std::string> argv = {
      CAVE_CLIENT_BIN, "generate", "--box",     Num(lo.x), Num(lo.y), Num(lo.z), Num(hi.x),
      Num(hi.y),       Num(hi.z),  "--threads", "2",       "--stats", gen_json,  "--quiet"};
  argv.insert(argv.end(), lod.begin(), lod.end());
  const ProgramResult gen = RunProgram(argv, milliseconds(240000), TestFile("generate.err"));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  const nlohmann::json gen_stats = nlohmann::json::parse(ReadFile(gen_json), nullptr, false);
  ASSERT_TRUE(gen_stats.is_object());
  // The same keys (levels in the names: "x,y,z@l") with the same hashes, so the server
  // made every chunk for the mask the shared rule gives it.
  ASSERT_GT(fetch.stats["chunk_hashes"].size(), 0u);
  EXPECT_EQ(fetch.stats["chunk_hashes"], gen_stats["chunk_hashes"]);
  EXPECT_TRUE(gen_stats["seamless"].get<bool>());
}

TEST_F(FetchLodTest, HeldCoverChunksAreSkippedOnlyWithTheirMask) {
  p::RegionRequest request = BoxRequest(1, Lo(), Hi());
  request.focus = info_.spawn;
  request.lod = kLevelStarts;

  // Receives `r` through a receiver built by the shared rule: every chunk must be one of
  // the cover's, with its mask; returns the chunks and the receiver's final event.
  auto receive = [&](const p::RegionRequest& r, std::vector<p::ChunkData>* chunks, size_t* total) {
    Expected<RegionReceiver> receiver = RegionReceiver::Create(r, info_, 4096);
    if (!receiver) {
      ADD_FAILURE() << receiver.error();
      return RegionReceiver::Event::kError;
    }
    *total = receiver->keys().size();
    if (Status sent = client_.Send(r, kMessageTimeout); !sent) {
      ADD_FAILURE() << sent.error();
      return RegionReceiver::Event::kError;
    }
    for (;;) {
      const StreamClient::Received m = client_.Receive(milliseconds(120000));
      if (m.status != StreamClient::Status::kOk) {
        ADD_FAILURE() << Describe(m);
        return RegionReceiver::Event::kError;
      }
      RegionReceiver::Outcome o;
      if (const auto* c = std::get_if<p::ChunkData>(&m.message)) {
        o = receiver->OnChunk(*c);
        chunks->push_back(*c);
      } else if (const auto* done = std::get_if<p::RegionComplete>(&m.message)) {
        o = receiver->OnComplete(*done);
        EXPECT_EQ(done->chunks_sent + done->chunks_skipped, done->chunks_total);
      } else if (const auto* e = std::get_if<p::Error>(&m.message)) {
        o = receiver->OnError(*e);
      }
      EXPECT_FALSE(o.violation()) << o.message;
      if (receiver->ended()) return o.event;
    }
  };

  std::vector<p::ChunkData> first;
  size_t total = 0;
  ASSERT_EQ(receive(request, &first, &total), RegionReceiver::Event::kComplete);
  ASSERT_EQ(first.size(), total);
  std::set<int> levels;
  const p::ChunkData* masked = nullptr;
  for (const p::ChunkData& c : first) {
    levels.insert(c.key.level);
    if (c.coarser_mask != 0 && masked == nullptr) masked = &c;
  }
  EXPECT_GE(levels.size(), 2u);
  ASSERT_NE(masked, nullptr) << "no chunk of the cover has a coarser neighbour";

  // Holding all of them: nothing is sent.
  p::RegionRequest again = request;
  again.request_id = 2;
  for (const p::ChunkData& c : first) again.held.push_back({c.key, c.hash, c.coarser_mask});
  std::vector<p::ChunkData> second;
  ASSERT_EQ(receive(again, &second, &total), RegionReceiver::Event::kComplete);
  EXPECT_TRUE(second.empty()) << second.size() << " chunks sent again";

  // Holding one with the same key and hash but another mask (as made for another cover):
  // that one is sent again, with its own mask.
  p::RegionRequest third = again;
  third.request_id = 3;
  for (p::HeldChunk& h : third.held) {
    if (h.key == masked->key) h.coarser_mask = 0;
  }
  std::vector<p::ChunkData> resent;
  ASSERT_EQ(receive(third, &resent, &total), RegionReceiver::Event::kComplete);
  ASSERT_EQ(resent.size(), 1u);
  EXPECT_EQ(resent[0].key, masked->key);
  EXPECT_EQ(resent[0].coarser_mask, masked->coarser_mask);
  EXPECT_EQ(resent[0].hash, masked->hash);
  client_.Close();
  const ServerProcess::Stopped stopped = server_.Stop();
  EXPECT_EQ(stopped.stats["chunks_skipped"], 2 * total - 1);
}

}  // namespace
}  // namespace cave::test
