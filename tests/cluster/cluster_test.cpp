// The cluster on loopback: scripts/cluster-local.sh runs three
// cave-server replicas behind Debian's haproxy, configured from docker/haproxy.cfg, and
// the real cave-client fetches through it. Proves that the balancer serves the same
// chunk hashes as one replica and as offline generation, that fetches survive a replica
// killed mid-stream (the client retries with backoff, as a game client would), and that
// a replica stopped with SIGTERM drains its client and exits 0.
//
// Skipped when haproxy is not installed (scripts/install-deps.sh installs it). Every
// wait is bounded; the whole suite takes about 15 s.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/client/http_get.h"
#include "tests/client/server_process.h"

namespace cave::test {
namespace {

using std::chrono::milliseconds;

// True if an executable `name` is on PATH.
bool OnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string file = dirs.substr(start, end - start) + "/" + name;
    if (end > start && ::access(file.c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

// True if PID is alive and runs a program whose command line contains `what` (so that
// a leftover is killed only if it is still ours, not a recycled pid).
bool Runs(pid_t pid, const std::string& what) {
  const std::string cmdline = ReadFile("/proc/" + std::to_string(pid) + "/cmdline");
  return cmdline.find(what) != std::string::npos;
}

// scripts/cluster-local.sh as a child process, with the pids and ports it announces.
class Cluster {
 public:
  struct Replica {
    pid_t pid = -1;
    uint16_t port = 0;
  };

  ~Cluster() {
    // Normally stopped by the test; after a failure, stop it and leave no strays.
    if (running_) Stop();
    for (const Replica& r : replicas_) {
      if (Runs(r.pid, "cave-server")) ::kill(r.pid, SIGKILL);
    }
    if (haproxy_pid_ > 0 && Runs(haproxy_pid_, "haproxy")) ::kill(haproxy_pid_, SIGKILL);
  }

  // Starts the script with `replicas` replicas (and `extra` flags) and waits (bounded)
  // for `balancer on`.
  bool Start(int replicas, std::string* error, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {"/bin/bash",    CAVE_CLUSTER_SCRIPT,
                                     "--replicas",   std::to_string(replicas),
                                     "--port",       "0",
                                     "--threads",    "1",
                                     "--cache-mb",   "64",
                                     "--server-bin", CAVE_SERVER_BIN,
                                     "--client-bin", CAVE_CLIENT_BIN,
                                     "--workdir",    TestFile("cluster")};
    argv.insert(argv.end(), extra.begin(), extra.end());
    stderr_path_ = TestFile("cluster.err");
    if (!script_.Start(argv, stderr_path_, error)) return false;
    running_ = true;
    // Three servers build the world (under a second each) and haproxy starts; 30 s is
    // for a loaded machine.
    const auto deadline = Clock::now() + milliseconds(30000);
    for (;;) {
      const auto line = NextLine(deadline);
      if (!line) {
        *error =
            "no 'balancer on' line from cluster-local.sh; its stderr:\n" + ReadFile(stderr_path_);
        return false;
      }
      int index = 0, pid = 0, port = 0;
      if (std::sscanf(line->c_str(), "replica %d pid %d on 127.0.0.1:%d", &index, &pid, &port) ==
          3) {
        replicas_.push_back({static_cast<pid_t>(pid), static_cast<uint16_t>(port)});
      } else if (std::sscanf(line->c_str(), "haproxy pid %d", &pid) == 1) {
        haproxy_pid_ = pid;
      } else if (std::sscanf(line->c_str(), "prometheus pid %d on 127.0.0.1:%d", &pid, &port) ==
                 2) {
        prometheus_port_ = static_cast<uint16_t>(port);
      } else if (std::sscanf(line->c_str(), "balancer on 127.0.0.1:%d", &port) == 1) {
        balancer_port_ = static_cast<uint16_t>(port);
        return replicas_.size() == static_cast<size_t>(replicas) && haproxy_pid_ > 0;
      }
    }
  }

  // Waits (bounded) for the script to report replica I's exit: its code, and its stats
  // line's JSON (null if it printed none).
  std::optional<int> WaitReplicaExit(size_t i, nlohmann::json* stats, milliseconds timeout) {
    const std::string exited = "replica " + std::to_string(i + 1) + " exited ";
    const std::string stats_prefix = "replica " + std::to_string(i + 1) + " stats ";
    const auto deadline = Clock::now() + timeout;
    std::optional<int> code;
    while (!code || (*code == 0 && stats->is_null())) {
      const auto line = NextLine(deadline);
      if (!line) break;
      if (line->rfind(exited, 0) == 0) code = std::stoi(line->substr(exited.size()));
      if (line->rfind(stats_prefix, 0) == 0) {
        *stats = nlohmann::json::parse(line->substr(stats_prefix.size()), nullptr, false);
      }
    }
    return code;
  }

  // SIGTERM to the script: it drains every replica and stops haproxy. Its exit code
  // (bounded wait), and in *stats the stats JSON of each replica that reported one.
  std::optional<int> Stop(std::map<size_t, nlohmann::json>* stats = nullptr) {
    running_ = false;
    script_.Signal(SIGTERM);
    const auto deadline = Clock::now() + milliseconds(30000);
    while (const auto line = NextLine(deadline)) {
      size_t i = 0;
      int consumed = 0;
      if (stats && std::sscanf(line->c_str(), "replica %zu stats %n", &i, &consumed) == 1 &&
          consumed > 0) {
        (*stats)[i - 1] = nlohmann::json::parse(line->substr(consumed), nullptr, false);
      }
    }
    return script_.Wait(std::max(
        milliseconds(0), std::chrono::duration_cast<milliseconds>(deadline - Clock::now())));
  }

  std::string balancer() const { return "127.0.0.1:" + std::to_string(balancer_port_); }
  // The port of the script's Prometheus (0 without --prometheus).
  uint16_t prometheus_port() const { return prometheus_port_; }
  const std::vector<Replica>& replicas() const { return replicas_; }
  std::string Address(size_t i) const {
    return "127.0.0.1:" + std::to_string(replicas_.at(i).port);
  }
  // Everything the script printed so far, for failure messages.
  std::string Transcript() const { return transcript_ + "stderr:\n" + ReadFile(stderr_path_); }

 private:
  std::optional<std::string> NextLine(Clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    auto line = script_.ReadLine(left);
    if (line) transcript_ += *line + "\n";
    return line;
  }

  ChildProcess script_;
  bool running_ = false;
  std::string stderr_path_, transcript_;
  std::vector<Replica> replicas_;
  pid_t haproxy_pid_ = -1;
  uint16_t balancer_port_ = 0;
  uint16_t prometheus_port_ = 0;
};

// A box around spawn, spawn + (shift_x, 0, 0) ± (half_xz, 8, half_xz) m, as --box
// arguments. Half sizes of 16 m meet 18 chunks of the default world, 32 m meet 50.
std::vector<std::string> BoxAroundSpawn(double shift_x, double half_xz = 16, double half_y = 8) {
  const ProgramResult info =
      RunProgram({CAVE_CLIENT_BIN, "info"}, milliseconds(20000), TestFile("info.err"));
  const nlohmann::json j = nlohmann::json::parse(info.out, nullptr, false);
  EXPECT_TRUE(j.is_object() && j.contains("spawn")) << info.out << info.err;
  if (!j.is_object() || !j.contains("spawn")) return {};
  const double x = j["spawn"][0].get<double>() + shift_x, y = j["spawn"][1].get<double>(),
               z = j["spawn"][2].get<double>();
  return {"--box",
          std::to_string(x - half_xz),
          std::to_string(y - half_y),
          std::to_string(z - half_xz),
          std::to_string(x + half_xz),
          std::to_string(y + half_y),
          std::to_string(z + half_xz)};
}

// "chunk_hashes" of a stats JSON file (null if missing or unreadable).
nlohmann::json ChunkHashes(const std::string& stats_path) {
  const nlohmann::json j = nlohmann::json::parse(ReadFile(stats_path), nullptr, false);
  return j.is_object() && j.contains("chunk_hashes") ? j["chunk_hashes"] : nlohmann::json();
}

// The chunk hashes of `cave-client generate` for the box (offline, no server).
nlohmann::json GenerateHashes(const std::vector<std::string>& box) {
  const std::string stats = TestFile("generate.json");
  std::vector<std::string> argv = {CAVE_CLIENT_BIN, "generate"};
  argv.insert(argv.end(), box.begin(), box.end());
  argv.insert(argv.end(), {"--stats", stats});
  const ProgramResult r = RunProgram(argv, milliseconds(60000), TestFile("generate.err"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return ChunkHashes(stats);
}

std::vector<std::string> FetchArgv(const std::string& server, const std::vector<std::string>& box,
                                   const std::string& stats) {
  std::vector<std::string> argv = {CAVE_CLIENT_BIN, "fetch", "--server", server};
  argv.insert(argv.end(), box.begin(), box.end());
  // 10 s without a message is a failure: a cut connection must not stall the retries.
  argv.insert(argv.end(), {"--stats", stats, "--timeout", "10", "--quiet"});
  return argv;
}

struct Fetched {
  std::optional<int> exit_code;
  nlohmann::json hashes;
  std::string err;
  int attempts = 0;
};

// One fetch of the box through `server`, bounded in time.
Fetched FetchOnce(const std::string& server, const std::vector<std::string>& box,
                  const std::string& name) {
  const std::string stats = TestFile(name + ".json");
  std::remove(stats.c_str());
  const ProgramResult r =
      RunProgram(FetchArgv(server, box, stats), milliseconds(30000), TestFile(name + ".err"));
  return {r.exit_code, r.exit_code == 0 ? ChunkHashes(stats) : nlohmann::json(), r.err, 1};
}

// Fetches with retries, as a game client reconnects: up to 6 attempts, waiting 100 ms
// and doubling (at most 3.1 s of waiting), every attempt itself bounded.
Fetched FetchWithRetry(const std::string& server, const std::vector<std::string>& box,
                       const std::string& name) {
  constexpr int kAttempts = 6;
  milliseconds backoff(100);
  Fetched f;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    f = FetchOnce(server, box, name + "." + std::to_string(attempt));
    f.attempts = attempt;
    if (f.exit_code == 0 || attempt == kAttempts) break;
    std::this_thread::sleep_for(backoff);
    backoff *= 2;
  }
  return f;
}

class ClusterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!OnPath("haproxy")) GTEST_SKIP() << "haproxy is not installed (scripts/install-deps.sh)";
  }
};

TEST_F(ClusterTest, BalancerServesTheHashesOfOneReplicaAndOfGenerate) {
  const auto start = Clock::now();
  Cluster cluster;
  std::string error;
  ASSERT_TRUE(cluster.Start(3, &error)) << error << cluster.Transcript();

  const std::vector<std::string> box = BoxAroundSpawn(0);
  ASSERT_FALSE(box.empty());
  const nlohmann::json reference = GenerateHashes(box);
  ASSERT_TRUE(reference.is_object() && !reference.empty());

  const Fetched direct = FetchOnce(cluster.Address(0), box, "direct");
  ASSERT_EQ(direct.exit_code, 0) << direct.err;
  EXPECT_EQ(direct.hashes, reference);
  // leastconn turns among replicas of equal load, so one after another these three
  // meet every replica; each must give the same hashes.
  for (int i = 0; i < 3; ++i) {
    const Fetched balanced = FetchOnce(cluster.balancer(), box, "balanced." + std::to_string(i));
    ASSERT_EQ(balanced.exit_code, 0) << balanced.err;
    EXPECT_EQ(balanced.hashes, reference) << "balanced fetch " << i;
  }
  const ProgramResult health =
      RunProgram({CAVE_CLIENT_BIN, "health", "--server", cluster.balancer()}, milliseconds(10000),
                 TestFile("health.err"));
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out.rfind("ok default generator ", 0), 0u) << health.out;

  std::map<size_t, nlohmann::json> stats;
  EXPECT_EQ(cluster.Stop(&stats), 0) << cluster.Transcript();
  // Every replica drained and reported; the four fetches reached more than one of them
  // (health checks and probes make connections, never requests).
  ASSERT_EQ(stats.size(), 3u) << cluster.Transcript();
  uint64_t requests = 0;
  int serving = 0;
  for (const auto& [i, s] : stats) {
    ASSERT_TRUE(s.is_object()) << "replica " << i + 1;
    requests += s.value("requests", uint64_t{0});
    serving += s.value("requests", uint64_t{0}) > 0 ? 1 : 0;
  }
  EXPECT_EQ(requests, 4u);
  EXPECT_GE(serving, 2);
  std::printf("[ cluster ] 4 fetches, %d replicas served, %.1f s\n", serving,
              std::chrono::duration<double>(Clock::now() - start).count());
}

TEST_F(ClusterTest, FetchesSurviveAKilledReplicaAndSigtermDrains) {
  const auto start = Clock::now();
  Cluster cluster;
  std::string error;
  ASSERT_TRUE(cluster.Start(3, &error)) << error << cluster.Transcript();
  // About 21 x 2 x 21 chunks around spawn, inside the world: cold, about half a second of streaming for a
  // one-worker replica, and the kill comes as soon as every fetch has its WorldInfo, so
  // it lands mid-stream however fast generation is.
  const std::vector<std::string> box = BoxAroundSpawn(0, 160, 12);
  ASSERT_FALSE(box.empty());
  const nlohmann::json reference = GenerateHashes(box);
  ASSERT_TRUE(reference.is_object() && reference.size() > 600u) << reference.size();

  // Three concurrent cold fetches (leastconn: one per replica), and replica 3 killed
  // while they stream. Its fetch is cut; retried with backoff, every fetch must end with
  // the offline hashes.
  std::vector<std::unique_ptr<ChildProcess>> fetches;
  for (int i = 0; i < 3; ++i) {
    fetches.push_back(std::make_unique<ChildProcess>());
    const std::string name = "during_kill." + std::to_string(i);
    // Not quiet: fetch prints its "fetch: ... world" line once it has the WorldInfo.
    std::vector<std::string> argv = FetchArgv(cluster.balancer(), box, TestFile(name + ".json"));
    argv.pop_back();  // --quiet
    ASSERT_TRUE(fetches.back()->Start(argv, TestFile(name + ".err"), &error)) << error;
  }
  for (auto& f : fetches) {
    const std::optional<std::string> line = f->ReadLine(milliseconds(20000));
    ASSERT_TRUE(line && line->rfind("fetch: ", 0) == 0) << line.value_or("(none)");
  }
  ::kill(cluster.replicas()[2].pid, SIGKILL);
  nlohmann::json killed_stats;
  EXPECT_EQ(cluster.WaitReplicaExit(2, &killed_stats, milliseconds(10000)), 128 + SIGKILL)
      << cluster.Transcript();
  int cut = 0;
  for (int i = 0; i < 3; ++i) {
    const std::string name = "during_kill." + std::to_string(i);
    fetches[i]->ReadAll(milliseconds(30000));
    const std::optional<int> code = fetches[i]->Wait(milliseconds(30000));
    ASSERT_TRUE(code.has_value()) << name << " did not end";
    if (*code == 0) {
      EXPECT_EQ(ChunkHashes(TestFile(name + ".json")), reference) << name;
      continue;
    }
    ++cut;
    const Fetched retried = FetchWithRetry(cluster.balancer(), box, name + ".retry");
    ASSERT_EQ(retried.exit_code, 0)
        << name << " failed " << retried.attempts << " retries; last: " << retried.err;
    EXPECT_EQ(retried.hashes, reference) << name;
  }
  EXPECT_GE(cut, 1) << "the killed replica's fetch was not cut";
  // With a replica down, new fetches through the balancer still succeed.
  for (int i = 0; i < 2; ++i) {
    const Fetched after =
        FetchWithRetry(cluster.balancer(), box, "after_kill." + std::to_string(i));
    ASSERT_EQ(after.exit_code, 0) << after.err;
    EXPECT_EQ(after.hashes, reference);
  }

  // SIGTERM to replica 2 while a client streams a cold region from it: the replica
  // drains (finishes what is in flight, says Goodbye) and exits 0 within its bound, and
  // its client ends cleanly: the whole region, or a Goodbye, never a cut connection.
  const std::vector<std::string> cold = BoxAroundSpawn(40);
  ASSERT_FALSE(cold.empty());
  ChildProcess draining;
  ASSERT_TRUE(draining.Start(FetchArgv(cluster.Address(1), cold, TestFile("drain.json")),
                             TestFile("drain.err"), &error))
      << error;
  std::this_thread::sleep_for(milliseconds(300));
  ::kill(cluster.replicas()[1].pid, SIGTERM);
  nlohmann::json drained;
  EXPECT_EQ(cluster.WaitReplicaExit(1, &drained, milliseconds(15000)), 0) << cluster.Transcript();
  ASSERT_TRUE(drained.is_object()) << cluster.Transcript();
  EXPECT_GE(drained.value("requests", 0), 1);
  draining.ReadAll(milliseconds(15000));
  const std::optional<int> drain_code = draining.Wait(milliseconds(15000));
  ASSERT_TRUE(drain_code.has_value()) << "the draining replica's client did not end";
  const std::string drain_err = ReadFile(TestFile("drain.err"));
  EXPECT_TRUE(*drain_code == 0 || drain_err.find("goodbye") != std::string::npos) << drain_err;

  // One replica left: the balancer still serves (a retry covers the moment before
  // haproxy's check notices that replica 2 stopped listening).
  const Fetched last = FetchWithRetry(cluster.balancer(), box, "last");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(last.hashes, reference);

  std::map<size_t, nlohmann::json> stats;
  EXPECT_EQ(cluster.Stop(&stats), 0) << cluster.Transcript();
  EXPECT_EQ(stats.size(), 1u) << cluster.Transcript();  // replica 1, the last one running
  std::printf("[ cluster ] %d of 3 fetches cut by the kill; drained client exit %d; %.1f s\n", cut,
              *drain_code, std::chrono::duration<double>(Clock::now() - start).count());
}

// The health answer the balancer and the probes rely on can fail: through a balancer
// whose only replica was killed, `cave-client health` reports unhealthy, quickly.
TEST_F(ClusterTest, HealthThroughTheBalancerFailsWithNoReplicaLeft) {
  Cluster cluster;
  std::string error;
  ASSERT_TRUE(cluster.Start(1, &error)) << error << cluster.Transcript();
  const std::vector<std::string> health = {CAVE_CLIENT_BIN,    "health",       "--server",
                                           cluster.balancer(), "--timeout-ms", "2000"};
  const ProgramResult up = RunProgram(health, milliseconds(10000), TestFile("up.err"));
  EXPECT_EQ(up.exit_code, 0) << up.err;

  ::kill(cluster.replicas()[0].pid, SIGKILL);
  nlohmann::json stats;
  EXPECT_EQ(cluster.WaitReplicaExit(0, &stats, milliseconds(10000)), 128 + SIGKILL)
      << cluster.Transcript();
  const auto start = Clock::now();
  const ProgramResult down = RunProgram(health, milliseconds(10000), TestFile("down.err"));
  EXPECT_EQ(down.exit_code, 1) << down.out;
  EXPECT_EQ(down.out, "");
  EXPECT_LT(Clock::now() - start, milliseconds(5000));
  // Nothing left to drain: the script still stops cleanly.
  EXPECT_EQ(cluster.Stop(), 0) << cluster.Transcript();
}

}  // namespace
}  // namespace cave::test

namespace cave::test {
namespace {

TEST_F(ClusterTest, ReplayAndALoadRunWithAKilledReplicaThroughTheBalancer) {
  Cluster cluster;
  std::string error;
  ASSERT_TRUE(cluster.Start(3, &error)) << error << cluster.Transcript();
  // The golden replay of the default world gives identical hashes through the balancer.
  const ProgramResult replay =
      RunProgram({CAVE_CLIENT_BIN, "replay", "--server", cluster.balancer(), "--manifest",
                  std::string(CAVE_GOLDEN_DIR) + "/replay_walk_seed1.json"},
                 milliseconds(60000), TestFile("replay.err"));
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;

  // A load run through the balancer while one replica is killed: its clients reconnect
  // with backoff and the run ends with no validation failure.
  ChildProcess load;
  const std::string json = TestFile("load.json");
  ASSERT_TRUE(
      load.Start({CAVE_CLIENT_BIN, "load", "--server", cluster.balancer(), "--clients", "12",
                  "--duration", "6", "--pattern", "walk", "--seed", "3", "--json", json},
                 TestFile("load.err"), &error))
      << error;
  std::this_thread::sleep_for(milliseconds(2000));
  ::kill(cluster.replicas()[0].pid, SIGKILL);
  load.ReadAll(milliseconds(40000));
  const std::optional<int> code = load.Wait(milliseconds(40000));
  ASSERT_TRUE(code.has_value()) << "the load run did not end";
  EXPECT_EQ(*code, 0) << ReadFile(TestFile("load.err"));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(json), nullptr, false);
  ASSERT_TRUE(report.is_object()) << ReadFile(TestFile("load.err"));
  EXPECT_EQ(report.value("validation_failures", -1), 0);
  EXPECT_EQ(report.value("connections_held", -1), 12);
  EXPECT_GT(report.value("chunks", 0), 0);
  EXPECT_TRUE(cluster.Stop().has_value());
}

}  // namespace
}  // namespace cave::test

namespace cave::test {
namespace {

// The value of a one-series instant query on the Prometheus at `port`, NaN if there is
// no such answer (yet).
double PrometheusValue(uint16_t port, const std::string& promql) {
  const HttpResponse r = HttpGet(port, "/api/v1/query?query=" + UrlEncode(promql));
  const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
  if (r.status != 200 || !j.is_object() || j["data"]["result"].size() != 1) return std::nan("");
  return std::stod(j["data"]["result"][0]["value"][1].get<std::string>());
}

TEST_F(ClusterTest, LocalPrometheusScrapesEveryReplica) {
  ASSERT_TRUE(OnPath("prometheus")) << "prometheus is not installed (scripts/install-deps.sh)";
  Cluster cluster;
  std::string error;
  ASSERT_TRUE(cluster.Start(2, &error, {"--prometheus"})) << error << cluster.Transcript();
  ASSERT_NE(cluster.prometheus_port(), 0) << cluster.Transcript();
  const std::string stats = TestFile("fetch.json");
  std::vector<std::string> fetch = {CAVE_CLIENT_BIN, "fetch", "--server", cluster.balancer()};
  const std::vector<std::string> box = BoxAroundSpawn(0, 8);
  fetch.insert(fetch.end(), box.begin(), box.end());
  fetch.insert(fetch.end(), {"--stats", stats, "--quiet"});
  const ProgramResult f = RunProgram(fetch, milliseconds(60000), TestFile("fetch.err"));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const double chunks =
      nlohmann::json::parse(ReadFile(stats), nullptr, false).value("chunks", -1.0);
  ASSERT_GT(chunks, 0);

  // Both replicas up, and the chunks the fetch got are the ones the replicas counted.
  double up = 0, sent = 0;
  const auto deadline = Clock::now() + milliseconds(30000);
  while (Clock::now() < deadline) {
    up = PrometheusValue(cluster.prometheus_port(), "count(up{job=\"cave\"} == 1)");
    sent = PrometheusValue(cluster.prometheus_port(), "sum(cave_chunks_sent_total{job=\"cave\"})");
    if (up == 2 && sent == chunks) break;
    std::this_thread::sleep_for(milliseconds(200));
  }
  EXPECT_EQ(up, 2) << cluster.Transcript();
  EXPECT_EQ(sent, chunks);
  EXPECT_EQ(cluster.Stop(), 0) << cluster.Transcript();
}

}  // namespace
}  // namespace cave::test
