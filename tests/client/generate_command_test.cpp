// `cave-client generate --lod` as a user runs it: a level-of-detail cover of a box around
// the default world's spawn, welded and validated offline.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/world/world.h"
#include "proto/world_spec_convert.h"
#include "tests/client/server_process.h"

namespace cave::test {
namespace {

std::string Num(double v) {
  return std::to_string(v);
}

struct GenerateRun {
  ProgramResult result;
  nlohmann::json stats;
};

// generate over spawn +- 128 m (x, z) and +- 64 m (y) with `flags`.
GenerateRun RunGenerate(const std::string& name, const std::vector<std::string>& flags) {
  const Expected<WorldSpec> spec = LoadWorldSpec("default");
  EXPECT_TRUE(spec.has_value());
  const Expected<World> world = World::Build(*spec);
  EXPECT_TRUE(world.has_value());
  const glm::dvec3 s = world->spawn(), lo = s - glm::dvec3(128, 64, 128),
                   hi = s + glm::dvec3(128, 64, 128);
  const std::string json = TestFile(name + ".json");
  std::remove(json.c_str());
  std::vector<std::string> argv = {CAVE_CLIENT_BIN, "generate", "--box",   Num(lo.x),
                                   Num(lo.y),       Num(lo.z),  Num(hi.x), Num(hi.y),
                                   Num(hi.z),       "--stats",  json,      "--quiet"};
  argv.insert(argv.end(), flags.begin(), flags.end());
  GenerateRun run{RunProgram(argv, milliseconds(300000), TestFile(name + ".err")), {}};
  if (run.result.exit_code == 0) run.stats = nlohmann::json::parse(ReadFile(json));
  return run;
}

// The same with --lod 16,32 first, then `extra`.
GenerateRun RunLod(const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> flags = {"--lod", "16,32"};
  flags.insert(flags.end(), extra.begin(), extra.end());
  return RunGenerate(name, flags);
}

// The cover holds three levels, welds into a closed manifold but for its outer boundary,
// and its chunks are the same whatever the thread count (and process).
TEST(GenerateCommandTest, LodCoverIsSeamlessAndThreadIndependent) {
  const GenerateRun one = RunLod("lod1", {"--threads", "1"});
  const GenerateRun two = RunLod("lod2", {"--threads", "2"});
  ASSERT_EQ(one.result.exit_code, 0) << one.result.err;
  ASSERT_EQ(two.result.exit_code, 0) << two.result.err;
  EXPECT_TRUE(one.stats["seamless"].get<bool>());
  EXPECT_EQ(one.stats["interior_open_edges"].get<int>(), 0);
  EXPECT_GT(one.stats["outer_open_edges"].get<int>(), 0);
  ASSERT_EQ(one.stats["levels"].size(), 3u);
  for (const auto& level : one.stats["levels"]) {
    EXPECT_GT(level["chunks"].get<int>(), 0);
    EXPECT_GT(level["triangles"].get<int>(), 0) << "level " << level["level"];
  }
  EXPECT_EQ(one.stats["chunk_hashes"], two.stats["chunk_hashes"]);
  size_t coarse = 0;
  for (const auto& [name, hash] : one.stats["chunk_hashes"].items())
    coarse += name.find('@') != std::string::npos;
  EXPECT_GT(coarse, 0u);
}

// A cover's level-0 chunks with no coarser neighbour are the plain level-0 chunks (the
// same bytes a plain request of that box gets); those next to a coarser chunk take its
// band, and some of them differ.
TEST(GenerateCommandTest, LodLevelZeroChunksWithoutCoarserNeighboursArePlainChunks) {
  const GenerateRun lod = RunLod("lod_plain", {"--threads", "2"});
  ASSERT_EQ(lod.result.exit_code, 0) << lod.result.err;
  // The same box without --lod: every chunk is level 0.
  const GenerateRun plain_run = RunGenerate("plain", {"--threads", "2"});
  ASSERT_EQ(plain_run.result.exit_code, 0) << plain_run.result.err;
  const nlohmann::json& plain = plain_run.stats;
  size_t same = 0, banded_differ = 0;
  for (const auto& [name, hash] : lod.stats["chunk_hashes"].items()) {
    if (name.find('@') != std::string::npos) continue;  // coarse
    ASSERT_TRUE(plain["chunk_hashes"].contains(name)) << name;
    if (!lod.stats["coarser_masks"].contains(name)) {
      EXPECT_EQ(hash, plain["chunk_hashes"][name]) << name;
      ++same;
    } else {
      banded_differ += hash != plain["chunk_hashes"][name];
    }
  }
  EXPECT_GT(same, 0u);
  EXPECT_GT(banded_differ, 0u);
}

TEST(GenerateCommandTest, BadLodArgumentsAreRefused) {
  const GenerateRun decreasing = RunLod("lod_bad", {"--lod", "48,24"});
  EXPECT_EQ(decreasing.result.exit_code, 2);
  EXPECT_NE(decreasing.result.err.find("increase"), std::string::npos) << decreasing.result.err;
  const GenerateRun junk = RunLod("lod_junk", {"--lod", "24,x"});
  EXPECT_EQ(junk.result.exit_code, 2);
  EXPECT_NE(junk.result.err.find("finite numbers"), std::string::npos) << junk.result.err;
  const GenerateRun view = RunLod("lod_view", {"--view", "sideways"});
  EXPECT_EQ(view.result.exit_code, 2);
  EXPECT_NE(view.result.err.find("--view"), std::string::npos) << view.result.err;
}

}  // namespace
}  // namespace cave::test
