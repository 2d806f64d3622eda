// `cave-client fetch` against the real cave-server: a fetched region equals the offline
// `generate`; two overlapping clients at once share the generation; held chunks are
// skipped; failures exit non-zero.
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/region.h"
#include "common/mesh/mesh_writer.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"
#include "tests/common/base/failure_reason.h"

namespace cave::test {
namespace {

// The world facts the tests need, from the server's own WorldInfo.
p::WorldInfo AskWorldInfo(const ServerProcess& server) {
  StreamClient client;
  std::string error;
  const std::optional<p::WorldInfo> info = ConnectAndHello(&client, server.port(), &error);
  EXPECT_TRUE(info) << error;
  return info.value_or(p::WorldInfo{});
}

std::vector<ChunkKey> Keys(const p::WorldInfo& info, const glm::dvec3& lo, const glm::dvec3& hi) {
  return ChunksOfBox(lo, hi, info.voxel_size, static_cast<int>(info.chunk_size));
}

TEST(FetchTest, EqualsOfflineGenerateChunkByChunkAndWelded) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const p::WorldInfo info = AskWorldInfo(server);
  // A box around spawn: 4 x 2 x 4 chunks of the default world, part air, part rock.
  const glm::dvec3 lo = info.spawn - glm::dvec3(24, 12, 24),
                   hi = info.spawn + glm::dvec3(24, 12, 24);
  const size_t chunks = Keys(info, lo, hi).size();

  const std::string fetch_ply = TestFile("fetch.ply");
  const FetchRun fetch = RunFetch(server.address(), lo, hi, "fetch", {"--out", fetch_ply});
  ASSERT_EQ(fetch.exit_code, 0) << fetch.err;

  const std::string gen_ply = TestFile("generate.ply"), gen_json = TestFile("generate.json");
  std::remove(gen_json.c_str());
  const ProgramResult gen = RunProgram(
      {CAVE_CLIENT_BIN, "generate", "--box", Num(lo.x), Num(lo.y), Num(lo.z), Num(hi.x), Num(hi.y),
       Num(hi.z), "--threads", "2", "--out", gen_ply, "--stats", gen_json, "--quiet"},
      milliseconds(120000), TestFile("generate.err"));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  const nlohmann::json gen_stats = nlohmann::json::parse(ReadFile(gen_json));

  // Chunk by chunk: the same keys with the same hashes.
  ASSERT_EQ(fetch.stats["chunk_hashes"].size(), chunks);
  EXPECT_EQ(fetch.stats["chunk_hashes"], gen_stats["chunk_hashes"]);
  EXPECT_EQ(fetch.stats["chunks_with_surface"], gen_stats["chunks_with_surface"]);
  EXPECT_TRUE(fetch.stats["seamless"].get<bool>());
  // As a welded mesh: the same file, and a real one.
  const std::string fetched = ReadFile(fetch_ply);
  EXPECT_FALSE(fetched.empty());
  EXPECT_TRUE(fetched == ReadFile(gen_ply)) << "the PLY files differ";
  const Expected<Mesh> mesh = ReadPly(fetch_ply);
  ASSERT_TRUE(mesh) << mesh.error();
  EXPECT_GT(mesh->triangles.size(), 1000u);
  EXPECT_EQ(mesh->triangles.size(), fetch.stats["triangles"].get<size_t>());
  EXPECT_EQ(fetch.stats["triangles"], gen_stats["triangles"]);
  EXPECT_GT(fetch.stats["bytes_per_triangle"].get<double>(), 0.0);

  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0) << server.Log();
  ASSERT_TRUE(stopped.stats.is_object()) << server.Log();
  EXPECT_EQ(stopped.stats["chunks_generated"], chunks);
  EXPECT_EQ(stopped.stats["chunks_sent"], chunks);
}

// A box across the world's corner: offline `generate` answers with the chunks the server
// streams (clipped to the world's bounds), not every chunk the box meets.
TEST(FetchTest, OfflineGenerateClipsAtTheWorldsEdgeAsTheServerDoes) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const p::WorldInfo info = AskWorldInfo(server);
  const glm::dvec3 lo = info.bounds_min - glm::dvec3(20), hi = info.bounds_min + glm::dvec3(20);
  const FetchRun fetch = RunFetch(server.address(), lo, hi, "corner", {});
  ASSERT_EQ(fetch.exit_code, 0) << fetch.err;
  const std::string gen_json = TestFile("corner_generate.json");
  std::remove(gen_json.c_str());
  const ProgramResult gen =
      RunProgram({CAVE_CLIENT_BIN, "generate", "--box", Num(lo.x), Num(lo.y), Num(lo.z), Num(hi.x),
                  Num(hi.y), Num(hi.z), "--threads", "2", "--stats", gen_json, "--quiet"},
                 milliseconds(120000), TestFile("corner_generate.err"));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  const nlohmann::json gen_stats = nlohmann::json::parse(ReadFile(gen_json));
  const size_t unclipped = Keys(info, lo, hi).size();
  ASSERT_GT(fetch.stats["chunk_hashes"].size(), 0u);
  EXPECT_LT(fetch.stats["chunk_hashes"].size(), unclipped);
  EXPECT_EQ(gen_stats["chunk_hashes"], fetch.stats["chunk_hashes"]);
  EXPECT_EQ(gen_stats["chunks"].get<size_t>(), fetch.stats["chunk_hashes"].size());
}

// The compressed wire encoding (fetch's default) and raw (what an older client gets)
// deliver the same chunks: equal hashes over the canonical bytes and the same welded
// file; meshopt at a quarter of raw's bytes per triangle, each counted by the server.
TEST(FetchTest, RawAndMeshoptGiveTheSameChunks) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const p::WorldInfo info = AskWorldInfo(server);
  const glm::dvec3 lo = info.spawn - glm::dvec3(16, 8, 16), hi = info.spawn + glm::dvec3(16, 8, 16);
  const std::string raw_ply = TestFile("raw.ply"), packed_ply = TestFile("meshopt.ply");
  const FetchRun raw =
      RunFetch(server.address(), lo, hi, "raw", {"--encoding", "raw", "--out", raw_ply});
  const FetchRun packed = RunFetch(server.address(), lo, hi, "meshopt", {"--out", packed_ply});
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  ASSERT_EQ(packed.exit_code, 0) << packed.err;
  EXPECT_EQ(raw.stats["encoding"], "raw");
  EXPECT_EQ(packed.stats["encoding"], "meshopt");
  EXPECT_EQ(raw.stats["chunk_hashes"], packed.stats["chunk_hashes"]);
  EXPECT_TRUE(ReadFile(raw_ply) == ReadFile(packed_ply)) << "the PLY files differ";
  const double raw_bpt = raw.stats["bytes_per_triangle"].get<double>();
  const double packed_bpt = packed.stats["bytes_per_triangle"].get<double>();
  EXPECT_GT(raw_bpt, 20.0);
  EXPECT_LT(packed_bpt, 6.0);
  EXPECT_GT(packed.stats["decode_seconds"].get<double>(), 0.0);
  const ServerProcess::Stopped stopped = server.Stop();
  ASSERT_TRUE(stopped.stats.is_object()) << server.Log();
  EXPECT_EQ(stopped.stats["wire"]["raw"]["chunks"], raw.stats["chunks"]);
  EXPECT_EQ(stopped.stats["wire"]["meshopt"]["chunks"], packed.stats["chunks"]);
  EXPECT_NEAR(stopped.stats["wire"]["meshopt"]["bytes_per_triangle"].get<double>(), packed_bpt,
              1e-9);
}

TEST(FetchTest, SphereGetsTheChunksOfTheSphere) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const p::WorldInfo info = AskWorldInfo(server);
  const double radius = 20;  // 33 of the 48 chunks of its bounding box
  const size_t chunks =
      ChunksOfSphere(info.spawn, radius, info.voxel_size, static_cast<int>(info.chunk_size)).size();
  const std::string stats = TestFile("sphere.json");
  std::remove(stats.c_str());
  const ProgramResult r = RunProgram(
      {CAVE_CLIENT_BIN, "fetch", "--server", server.address(), "--sphere", Num(info.spawn.x),
       Num(info.spawn.y), Num(info.spawn.z), Num(radius), "--stats", stats},
      milliseconds(60000), TestFile("sphere.err"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The human summary names the chunk count and the verdict.
  EXPECT_NE(r.out.find(std::to_string(chunks) + " chunks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seamless"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(stats));
  EXPECT_EQ(j["chunks"], chunks);
  EXPECT_LT(chunks, Keys(info, info.spawn - radius, info.spawn + radius).size());
  EXPECT_EQ(server.Stop().exit_code, 0);
}

TEST(FetchTest, TwoOverlappingClientsAtOnceShareTheGeneration) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const p::WorldInfo info = AskWorldInfo(server);
  const glm::dvec3 s = info.spawn;
  const glm::dvec3 lo_a = s + glm::dvec3(-24, -8, -16), hi_a = s + glm::dvec3(8, 8, 16);
  const glm::dvec3 lo_b = s + glm::dvec3(-8, -8, -16), hi_b = s + glm::dvec3(24, 8, 16);
  const std::vector<ChunkKey> a = Keys(info, lo_a, hi_a), b = Keys(info, lo_b, hi_b);
  std::vector<ChunkKey> both, either;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(either));
  ASSERT_GE(both.size(), 4u);
  ASSERT_GT(either.size(), both.size());

  // Two fetch processes at once.
  auto start = [&](const glm::dvec3& lo, const glm::dvec3& hi, const std::string& name,
                   ChildProcess* child) {
    std::remove(TestFile(name + ".json").c_str());
    return child->Start(FetchArgv(server.address(), lo, hi, TestFile(name + ".json")),
                        TestFile(name + ".err"), &error);
  };
  ChildProcess first, second;
  ASSERT_TRUE(start(lo_a, hi_a, "a", &first)) << error;
  ASSERT_TRUE(start(lo_b, hi_b, "b", &second)) << error;
  first.ReadAll(milliseconds(60000));
  second.ReadAll(milliseconds(60000));
  EXPECT_EQ(first.Wait(milliseconds(60000)), 0) << ReadFile(TestFile("a.err"));
  EXPECT_EQ(second.Wait(milliseconds(60000)), 0) << ReadFile(TestFile("b.err"));
  for (const auto& [name, keys] : {std::pair{"a", &a}, std::pair{"b", &b}}) {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(TestFile(std::string(name) + ".json")));
    EXPECT_TRUE(j["ok"].get<bool>()) << name;
    EXPECT_TRUE(j["seamless"].get<bool>()) << name;
    EXPECT_EQ(j["chunks"], keys->size()) << name;
  }

  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0) << server.Log();
  ASSERT_TRUE(stopped.stats.is_object()) << server.Log();
  // Every chunk of the union generated once; the overlap served from the cache or by
  // joining the generation already under way.
  EXPECT_EQ(stopped.stats["chunks_generated"], either.size()) << stopped.stats.dump();
  EXPECT_GE(stopped.stats["cache_hits"].get<uint64_t>() +
                stopped.stats["single_flight_joins"].get<uint64_t>(),
            both.size())
      << stopped.stats.dump();
  EXPECT_EQ(stopped.stats["chunks_sent"], a.size() + b.size());
}

TEST(FetchTest, HeldChunksAreSkippedUnlessTheirHashIsStale) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  StreamClient client;
  const std::optional<p::WorldInfo> info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  const glm::dvec3 lo = info->spawn - 8.0, hi = info->spawn + 8.0;
  const size_t total = Keys(*info, lo, hi).size();
  ASSERT_GE(total, 2u);

  // Receives request `id` to its end: the chunks sent, and the RegionComplete.
  auto receive_all = [&](uint32_t id, std::vector<p::ChunkData>* chunks) {
    for (;;) {
      const StreamClient::Received r = client.Receive(kMessageTimeout);
      if (r.status != StreamClient::Status::kOk) {
        ADD_FAILURE() << Describe(r);
        return p::RegionComplete{};
      }
      if (const auto* c = std::get_if<p::ChunkData>(&r.message)) {
        EXPECT_EQ(c->request_id, id);
        chunks->push_back(*c);
      } else if (const auto* done = std::get_if<p::RegionComplete>(&r.message)) {
        return *done;
      } else {
        ADD_FAILURE() << "unexpected " << Describe(r);
        return p::RegionComplete{};
      }
    }
  };
  std::vector<p::ChunkData> first;
  ASSERT_EQ(testing::FailureReason(client.Send(BoxRequest(1, lo, hi), kMessageTimeout)), "");
  const p::RegionComplete done1 = receive_all(1, &first);
  ASSERT_EQ(first.size(), total);
  EXPECT_EQ(done1.chunks_sent, total);

  // Again, holding all of them, one with a wrong hash: only that one comes back.
  p::RegionRequest again = BoxRequest(2, lo, hi);
  for (const p::ChunkData& c : first) again.held.push_back({c.key, c.hash});
  again.held.front().hash ^= 1;
  std::vector<p::ChunkData> second;
  ASSERT_EQ(testing::FailureReason(client.Send(again, kMessageTimeout)), "");
  const p::RegionComplete done2 = receive_all(2, &second);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].key, first.front().key);
  EXPECT_EQ(second[0].hash, first.front().hash);
  EXPECT_EQ(done2.chunks_total, total);
  EXPECT_EQ(done2.chunks_sent, 1u);
  EXPECT_EQ(done2.chunks_skipped, total - 1);
  EXPECT_FALSE(done2.cancelled);
  client.Close();
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.stats["chunks_skipped"], total - 1);
}

TEST(FetchTest, ChunksArriveNearestFirstToTheFocus) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  StreamClient client;
  const std::optional<p::WorldInfo> info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  const int size = static_cast<int>(info->chunk_size);
  const glm::dvec3 lo = info->spawn - 16.0, hi = info->spawn + 16.0;
  // With a focus in one corner (so that the order is far from key order), and without
  // one (the region's centre).
  for (const std::optional<glm::dvec3>& focus :
       {std::optional<glm::dvec3>(lo), std::optional<glm::dvec3>()}) {
    const uint32_t id = focus ? 1 : 2;
    p::RegionRequest request = BoxRequest(id, lo, hi);
    request.focus = focus;
    std::vector<ChunkKey> expected = Keys(*info, lo, hi);
    SortNearestFirst(&expected, focus.value_or(0.5 * (lo + hi)), info->voxel_size, size);
    ASSERT_EQ(testing::FailureReason(client.Send(request, kMessageTimeout)), "");
    std::vector<ChunkKey> order;
    for (;;) {
      const StreamClient::Received r = client.Receive(kMessageTimeout);
      ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
      if (const auto* c = std::get_if<p::ChunkData>(&r.message)) {
        order.push_back(c->key);
        continue;
      }
      ASSERT_TRUE(std::holds_alternative<p::RegionComplete>(r.message)) << Describe(r);
      break;
    }
    EXPECT_EQ(order, expected) << "request " << id;
  }
  client.Close();
  EXPECT_EQ(server.Stop().exit_code, 0);
}

TEST(FetchTest, ExitsNonZeroOnAServerError) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const p::WorldInfo info = AskWorldInfo(server);
  // A box inside the world meeting more chunks than the server allows (and fewer than
  // the client's own bound): whole x and y extents, as many z slabs as it takes.
  const double side = info.voxel_size * info.chunk_size;
  const glm::dvec3 lo = info.bounds_min + 1.0;
  glm::dvec3 hi = info.bounds_max - 1.0;
  const size_t slab = Keys(info, lo, glm::dvec3(hi.x, hi.y, lo.z)).size();
  hi.z = lo.z + side * static_cast<double>(info.limits.max_chunks_per_request / slab + 1);
  ASSERT_LT(hi.z, info.bounds_max.z);
  const size_t count = Keys(info, lo, hi).size();
  ASSERT_GT(count, info.limits.max_chunks_per_request);
  ASSERT_LT(count, 50000u);
  const FetchRun f = RunFetch(server.address(), lo, hi, "huge");
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("too_many_chunks"), std::string::npos) << f.err;
  ASSERT_TRUE(f.stats.is_object());
  EXPECT_FALSE(f.stats["ok"].get<bool>());
  EXPECT_FALSE(f.stats["errors"].empty());
  EXPECT_EQ(server.Stop().exit_code, 0);
}

TEST(FetchTest, ExitsNonZeroWithoutAServer) {
  // A port that was just free: the server that had it is gone.
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1"}, &error)) << error;
  const std::string address = server.address();
  EXPECT_EQ(server.Stop().exit_code, 0);
  const FetchRun f = RunFetch(address, glm::dvec3(0), glm::dvec3(1), "refused", {"--timeout", "5"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("connect"), std::string::npos) << f.err;
}

}  // namespace
}  // namespace cave::test
