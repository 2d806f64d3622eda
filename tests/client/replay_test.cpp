// `cave-client record` / `replay` against the real cave-server: the golden manifest of the default
// world replays against a fresh server; recording the same walk again gives the same manifest; a
// manifest with one changed hash, a missing chunk or another generator version fails, naming the
// request and the chunk.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/client/server_process.h"

namespace cave::test {
namespace {

const milliseconds kRunTimeout{120000};

std::string GoldenWalk() {
  return std::string(CAVE_GOLDEN_DIR) + "/replay_walk_seed1.json";
}

ProgramResult Replay(const ServerProcess& server, const std::string& manifest,
                     const std::string& name) {
  return RunProgram(
      {CAVE_CLIENT_BIN, "replay", "--server", server.address(), "--manifest", manifest},
      kRunTimeout, TestFile(name + ".err"));
}

// The golden manifest, changed by `edit`, written to TestFile(name + ".json").
std::string Tampered(const std::string& name, void (*edit)(nlohmann::ordered_json*)) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ReadFile(GoldenWalk()));
  edit(&j);
  const std::string path = TestFile(name + ".json");
  std::ofstream(path) << j.dump(1);
  return path;
}

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(server_.Start({"--threads", "2"}, &error)) << error;
  }
  ServerProcess server_;
};

TEST_F(ReplayTest, GoldenWalkManifestReplaysAgainstAFreshServer) {
  const nlohmann::json golden = nlohmann::json::parse(ReadFile(GoldenWalk()));
  ASSERT_EQ(golden["requests"].size(), 10u);
  const ProgramResult r = Replay(server_, GoldenWalk(), "golden");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("10 requests"), std::string::npos) << r.out;
}

TEST_F(ReplayTest, RecordingTheSameWalkAgainGivesTheGoldenManifest) {
  const std::string path = TestFile("walk.json");
  const ProgramResult r =
      RunProgram({CAVE_CLIENT_BIN, "record", "--server", server_.address(), "--pattern", "walk",
                  "--seed", "1", "--requests", "10", "--manifest", path},
                 kRunTimeout, TestFile("record.err"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(ReadFile(path)), nlohmann::json::parse(ReadFile(GoldenWalk())));
}

TEST_F(ReplayTest, AnotherSeedRecordsAnotherPathThatReplays) {
  const std::string path = TestFile("hotspot.json");
  const ProgramResult rec =
      RunProgram({CAVE_CLIENT_BIN, "record", "--server", server_.address(), "--pattern", "hotspot",
                  "--seed", "7", "--requests", "3", "--manifest", path},
                 kRunTimeout, TestFile("record.err"));
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  const nlohmann::json m = nlohmann::json::parse(ReadFile(path));
  const nlohmann::json golden = nlohmann::json::parse(ReadFile(GoldenWalk()));
  ASSERT_EQ(m["requests"].size(), 3u);
  EXPECT_NE(m["requests"][1]["region"], golden["requests"][1]["region"]);
  const ProgramResult r = Replay(server_, path, "replay");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A level-of-detail walk (far view 300 m, three levels): recorded, the manifest names
// coarse chunks and the policy, and it replays identically; the held set is re-sent as
// the client moves.
TEST_F(ReplayTest, ALevelOfDetailWalkRecordsAndReplays) {
  const std::string path = TestFile("lod.json");
  const ProgramResult rec = RunProgram(
      {CAVE_CLIENT_BIN, "record", "--server", server_.address(), "--pattern", "walk", "--seed", "3",
       "--requests", "3", "--lod", "32,64", "--radius", "300", "--manifest", path},
      kRunTimeout, TestFile("record_lod.err"));
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  const nlohmann::json m = nlohmann::json::parse(ReadFile(path));
  ASSERT_EQ(m["requests"].size(), 3u);
  EXPECT_EQ(m["requests"][0]["lod"], nlohmann::json::array({32.0, 64.0}));
  size_t coarse = 0, fine = 0;
  for (const auto& [name, hash] : m["requests"][0]["chunks"].items())
    (name.find('@') != std::string::npos ? coarse : fine) += 1;
  EXPECT_GT(coarse, 0u);
  EXPECT_GT(fine, 0u);
  const ProgramResult r = Replay(server_, path, "replay_lod");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(ReplayTest, AChangedHashFailsNamingTheRequestAndChunk) {
  const std::string path = Tampered("hash", [](nlohmann::ordered_json* j) {
    auto& chunks = (*j)["requests"][2]["chunks"];
    auto it = chunks.begin();
    std::string hash = it.value();
    hash[15] = hash[15] == '0' ? '1' : '0';
    it.value() = hash;
  });
  const auto j = nlohmann::ordered_json::parse(ReadFile(path));
  const std::string key = j["requests"][2]["chunks"].begin().key();  // "x,y,z"
  std::string named = "chunk (" + key + ")";
  for (size_t c = named.find(','); c != std::string::npos; c = named.find(',', c + 2)) {
    named.insert(c + 1, " ");
  }
  const ProgramResult r = Replay(server_, path, "hash");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("request 3 of 10"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(named + ": hash"), std::string::npos) << named << "\n" << r.err;
}

TEST_F(ReplayTest, AChunkTheManifestLacksFails) {
  const std::string path = Tampered("missing", [](nlohmann::ordered_json* j) {
    auto& chunks = (*j)["requests"][0]["chunks"];
    chunks.erase(chunks.begin());
  });
  const ProgramResult r = Replay(server_, path, "missing");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("request 1 of 10"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("received but not in the manifest"), std::string::npos) << r.err;
}

TEST_F(ReplayTest, AnotherGeneratorVersionFailsBeforeAnyRequest) {
  const std::string path = Tampered("version", [](nlohmann::ordered_json* j) {
    (*j)["world"]["generator_version"] = (*j)["world"]["generator_version"].get<int>() + 1;
  });
  const ProgramResult r = Replay(server_, path, "version");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("generator version"), std::string::npos) << r.err;
}

TEST_F(ReplayTest, AMalformedManifestIsABadArgument) {
  const std::string path = Tampered("malformed", [](nlohmann::ordered_json* j) {
    (*j)["requests"][0]["chunks"]["1,2"] = "0000000000000000";
  });
  const ProgramResult r = Replay(server_, path, "malformed");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad chunk key \"1,2\""), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cave::test
