// A bounded soak: 64
// walking clients against a server with a small cache for CAVE_SOAK_SECONDS (default
// 20 s; 8 s under AddressSanitizer, which is several times slower), then: no chunk
// failed validation, every client held its connection, the server's resident memory
// grew by at most the cache budget plus kPerConnectionBytes per client, and once the
// clients are gone its open descriptors are back to the count before they came.
#include <dirent.h>

#include <cstdlib>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/client/server_process.h"

namespace cave::test {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kDefaultSeconds = 8;
// ASan's quarantine (256 MiB by default) holds freed memory back on purpose and its
// shadow adds an eighth: the bound is then one of leaks, not of a tight footprint.
constexpr uint64_t kSanitizerSlackBytes = uint64_t{384} << 20;
#else
constexpr int kDefaultSeconds = 20;
constexpr uint64_t kSanitizerSlackBytes = 0;
#endif
constexpr int kClients = 64;
constexpr uint64_t kCacheMb = 32;
// Per connection the server holds a session, its request state (a few chunk lists) and
// at most max_chunks_in_flight chunks being generated or queued plus whatever the
// socket queue holds; the walk keeps that far below max_send_queue_bytes (8 MiB). 2 MiB
// per connection is the bound this test holds the server to (measured: well under).
constexpr uint64_t kPerConnectionBytes = uint64_t{2} << 20;

int SoakSeconds() {
  const char* env = std::getenv("CAVE_SOAK_SECONDS");
  const int s = env ? std::atoi(env) : kDefaultSeconds;
  return s > 0 && s <= 3600 ? s : kDefaultSeconds;
}

int OpenFds(pid_t pid) {
  DIR* dir = ::opendir(("/proc/" + std::to_string(pid) + "/fd").c_str());
  if (!dir) return -1;
  int n = 0;
  while (const dirent* e = ::readdir(dir)) n += e->d_name[0] != '.';
  ::closedir(dir);
  return n;
}

TEST(SoakTest, MemoryAndDescriptorsStayBoundedUnderLoad) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2", "--cache-mb", std::to_string(kCacheMb)}, &error))
      << error;
  const uint64_t rss_start = ProcStatusKb(server.pid(), "VmRSS") * 1024;
  const int fds_start = OpenFds(server.pid());
  ASSERT_GT(rss_start, 0u);
  ASSERT_GT(fds_start, 0);

  const int seconds = SoakSeconds();
  const std::string json = TestFile("load.json");
  const ProgramResult r = RunProgram(
      {CAVE_CLIENT_BIN, "load", "--server", server.address(), "--clients", std::to_string(kClients),
       "--duration", std::to_string(seconds), "--pattern", "walk", "--json", json},
      milliseconds(1000 * (seconds + 60)), TestFile("load.err"));
  const uint64_t rss_end = ProcStatusKb(server.pid(), "VmRSS") * 1024;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(report["validation_failures"], 0);
  EXPECT_EQ(report["connections_held"], kClients);
  EXPECT_GT(report["chunks"].get<uint64_t>(), 0u);
  EXPECT_GT(report["latency_ms"]["region"]["count"].get<uint64_t>(), 0u);

  const uint64_t bound =
      rss_start + (kCacheMb << 20) + kClients * kPerConnectionBytes + kSanitizerSlackBytes;
  EXPECT_LE(rss_end, bound) << "RSS " << rss_start / 1024 << " kB at start, " << rss_end / 1024
                            << " kB at the end";
  // The clients are gone once `load` exited; the server notices within its I/O loop.
  int fds_end = OpenFds(server.pid());
  for (int i = 0; i < 100 && fds_end != fds_start; ++i) {
    std::this_thread::sleep_for(milliseconds(50));
    fds_end = OpenFds(server.pid());
  }
  EXPECT_EQ(fds_end, fds_start);
  std::printf(
      "soak: %d clients %d s: RSS %llu -> %llu kB (%.1f kB per client over the start), "
      "fds %d -> %d, %s chunks, region p99 %s ms\n",
      kClients, seconds, static_cast<unsigned long long>(rss_start / 1024),
      static_cast<unsigned long long>(rss_end / 1024),
      (static_cast<double>(rss_end) - static_cast<double>(rss_start)) / 1024 / kClients, fds_start,
      fds_end, report["chunks"].dump().c_str(),
      report["latency_ms"]["region"]["p99"].dump().c_str());

  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0);
  EXPECT_EQ(stopped.stats["connections_accepted"], kClients);
}

}  // namespace
}  // namespace cave::test
