// `cave-client load` against the real cave-server: a short run of a few clients per
// pattern reports throughput, latency and how every request ended, with no validation failure and
// every connection held; --plot writes a PNG; clients that cannot connect make the run fail.
#include <signal.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/client/server_process.h"

namespace cave::test {
namespace {

struct LoadRun {
  ProgramResult program;
  nlohmann::json report;  // null if none was written
};

LoadRun RunLoad(const std::string& address, const std::vector<std::string>& extra,
                const std::string& name) {
  const std::string json = TestFile(name + ".json");
  std::remove(json.c_str());
  std::vector<std::string> argv = {CAVE_CLIENT_BIN, "load", "--server", address, "--json", json};
  argv.insert(argv.end(), extra.begin(), extra.end());
  LoadRun run{RunProgram(argv, milliseconds(60000), TestFile(name + ".err")), nullptr};
  const std::string text = ReadFile(json);
  if (!text.empty()) run.report = nlohmann::json::parse(text, nullptr, false);
  return run;
}

class LoadTest : public ::testing::TestWithParam<std::string> {};

TEST_P(LoadTest, ReportsThroughputAndLatencyWithNoValidationFailure) {
  const std::string pattern = GetParam();
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  // Walkers start with the view of spawn: with it in the cache their first requests
  // complete in milliseconds however slow generation is (under ASan it is slower than
  // the walk, and requests still open at the next view change are cancelled).
  const bool walk = pattern == "walk";
  if (walk) {
    const ProgramResult warm = RunProgram({CAVE_CLIENT_BIN, "record", "--server", server.address(),
                                           "--requests", "1", "--manifest", TestFile("warm.json")},
                                          milliseconds(60000), TestFile("warm.err"));
    ASSERT_EQ(warm.exit_code, 0) << warm.err;
  }
  const std::string png = TestFile("plot.png");
  std::remove(png.c_str());
  const int clients = 6;
  const LoadRun run = RunLoad(server.address(),
                              {"--clients", std::to_string(clients), "--duration", "3", "--pattern",
                               pattern, "--seed", "3", "--plot", png},
                              "load");
  ASSERT_EQ(run.program.exit_code, 0) << run.program.out << run.program.err;
  const nlohmann::json& j = run.report;
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["clients"], clients);
  EXPECT_GE(j["duration_s"].get<double>(), 3.0);
  EXPECT_EQ(j["validation_failures"], 0);
  EXPECT_EQ(j["connections_held"], clients);
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
  // Every request ended exactly one way: completed, cancelled, failed, or still open
  // when the run ended (abandoned) — at most a few per client, the cancelled ones whose
  // RegionComplete was still on its way and the current one.
  const int requests = j["requests"].get<int>();
  const int abandoned = j["requests_abandoned"].get<int>();
  EXPECT_GE(requests, clients);
  EXPECT_EQ(j["requests_completed"].get<int>() + j["requests_cancelled"].get<int>() +
                j["requests_failed"].get<int>() + abandoned,
            requests);
  EXPECT_EQ(j["requests_failed"], 0);
  EXPECT_LE(abandoned, clients * 8);  // max_requests_in_flight per connection
  EXPECT_GT(j["chunks"].get<int>(), 0);
  EXPECT_GT(j["chunks_per_s"].get<double>(), 0);
  EXPECT_GT(j["bytes_per_s"].get<double>(), 0);
  EXPECT_GT(j["latency_ms"]["first_chunk"]["count"].get<int>(), 0);
  EXPECT_EQ(j["latency_ms"]["region"]["count"], j["requests_completed"]);
  if (walk) {
    EXPECT_GE(j["requests_completed"].get<int>(), clients);
  }
  for (const char* kind : {"first_chunk", "region"}) {
    const nlohmann::json& l = j["latency_ms"][kind];
    if (l["count"] == 0) continue;
    EXPECT_GT(l["p50"].get<double>(), 0) << kind;
    EXPECT_LE(l["p50"].get<double>(), l["p90"].get<double>()) << kind;
    EXPECT_LE(l["p90"].get<double>(), l["p99"].get<double>()) << kind;
    EXPECT_LE(l["p99"].get<double>(), l["max"].get<double>()) << kind;
  }
  EXPECT_EQ(ReadFile(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  // The server agrees: every request the clients counted reached it.
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.stats["connections_accepted"], clients + (walk ? 1 : 0));
  EXPECT_EQ(stopped.stats["requests"].get<int>(), requests + (walk ? 1 : 0));
}

INSTANTIATE_TEST_SUITE_P(Patterns, LoadTest, ::testing::Values("walk", "random", "hotspot"));

TEST(LoadReconnectTest, ClientsReconnectWhenTheServerIsKilledAndComesBack) {
  ServerProcess first;
  std::string error;
  ASSERT_TRUE(first.Start({"--threads", "2"}, &error)) << error;
  const std::string port = std::to_string(first.port());
  const std::string json = TestFile("load.json");
  std::remove(json.c_str());
  ChildProcess load;
  ASSERT_TRUE(load.Start({CAVE_CLIENT_BIN, "load", "--server", first.address(), "--clients", "4",
                          "--duration", "10", "--pattern", "hotspot", "--json", json},
                         TestFile("load.err"), &error))
      << error;
  std::this_thread::sleep_for(milliseconds(1500));
  ::kill(first.pid(), SIGKILL);  // no Goodbye: the connections just drop
  // The same port again, as a restarted replica would be.
  ChildProcess second;
  ASSERT_TRUE(
      second.Start({CAVE_SERVER_BIN, "--host", "127.0.0.1", "--port", port, "--threads", "2"},
                   TestFile("second.log"), &error))
      << error;
  const std::optional<std::string> line = second.ReadLine(milliseconds(15000));
  ASSERT_EQ(line.value_or(""), "listening on 127.0.0.1:" + port);
  const std::string out = load.ReadAll(milliseconds(60000));
  ASSERT_EQ(load.Wait(milliseconds(10000)), 0) << out << ReadFile(TestFile("load.err"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["validation_failures"], 0);
  EXPECT_EQ(j["connections_held"], 4);
  EXPECT_GE(j["reconnects"].get<int>(), 4);
  // Every client came back to the second server and went on asking for its view.
  second.Signal(SIGTERM);
  nlohmann::json stats;
  for (int lines = 0; lines < 10 && stats.is_null(); ++lines) {
    const std::optional<std::string> l = second.ReadLine(milliseconds(15000));
    if (!l) break;
    if (l->rfind("stats ", 0) == 0) stats = nlohmann::json::parse(l->substr(6), nullptr, false);
  }
  EXPECT_EQ(second.Wait(milliseconds(15000)), 0);
  ASSERT_TRUE(stats.is_object());
  EXPECT_EQ(stats["connections_accepted"], 4);
  EXPECT_GE(stats["requests"].get<int>(), 4);
  EXPECT_GT(stats["chunks_sent"].get<int>() + stats["chunks_skipped"].get<int>(), 0);
}

TEST(LoadFailureTest, NoServerMeansEveryConnectionFailed) {
  // A port nobody listens on: bind, learn it, close (nothing else of ours uses it).
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1"}, &error)) << error;
  const std::string address = server.address();
  server.Stop();
  const LoadRun run = RunLoad(address, {"--clients", "3", "--duration", "1"}, "refused");
  EXPECT_EQ(run.program.exit_code, 1) << run.program.err;
  ASSERT_TRUE(run.report.is_object());
  EXPECT_EQ(run.report["never_connected"], 3);
  EXPECT_EQ(run.report["connections_held"], 0);
  EXPECT_GT(run.report["errors"]["connect"].get<int>(), 0);
  EXPECT_GT(run.report["reconnects"].get<int>(), 0);
}

// Level-of-detail clients: each walks with a 300 m cover around it (three levels),
// re-requesting it with its held (key, mask) set as it moves; every chunk checked, none
// failing validation, every request ending.
TEST(LoadLodTest, LodClientsWalkWithAFarView) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2"}, &error)) << error;
  const LoadRun run = RunLoad(
      server.address(),
      {"--clients", "2", "--duration", "4", "--seed", "5", "--lod", "32,64", "--radius", "300"},
      "load_lod");
  ASSERT_EQ(run.program.exit_code, 0) << run.program.out << run.program.err;
  ASSERT_TRUE(run.report.is_object());
  EXPECT_EQ(run.report["lod_level_start"], nlohmann::json::array({32.0, 64.0}));
  EXPECT_GT(run.report["chunks"].get<int>(), 0);
  EXPECT_EQ(run.report["validation_failures"].get<int>(), 0);
  EXPECT_EQ(run.report["requests_failed"].get<int>(), 0);
  EXPECT_EQ(run.report["connections_held"].get<int>(), 2);
}

TEST(LoadFailureTest, BadArgumentsAreRefused) {
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--clients", "0", "--duration", "1"},
        {"--clients", "1025", "--duration", "1"},
        {"--clients", "1", "--duration", "0"},
        {"--clients", "1", "--duration", "1", "--pattern", "fly"},
        {"--clients", "1", "--duration", "1", "--lod", "64,32"},
        {"--clients", "1", "--duration", "1", "--radius", "300"}}) {
    const LoadRun run = RunLoad("127.0.0.1:1", extra, "bad");
    EXPECT_EQ(run.program.exit_code, 2) << extra[1] << " " << extra[3];
  }
}

}  // namespace
}  // namespace cave::test
