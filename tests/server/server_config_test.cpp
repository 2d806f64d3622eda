#include "server/server_config.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace cave {
namespace {

TEST(ServerConfig, DefaultsAreTheDocumentedLimits) {
  const ServerConfig c;
  EXPECT_EQ(c.max_frame_bytes, 64u * 1024u);
  EXPECT_EQ(c.max_chunks_per_request, 4096u);
  EXPECT_EQ(c.max_requests_in_flight, 8u);
  EXPECT_EQ(c.max_chunks_in_flight, 64u);
  EXPECT_EQ(c.max_send_queue_bytes, 8u << 20);
  EXPECT_EQ(c.handshake_timeout_ms, 5000u);
  EXPECT_EQ(c.idle_timeout_ms, 60000u);
  EXPECT_EQ(c.max_connections, 1024u);
  EXPECT_EQ(c.cache_mb, 256u);
  EXPECT_GE(WorkerThreads(c), 1u);
  const protocol::ServerLimits l = LimitsOf(c);
  EXPECT_EQ(l.max_frame_bytes, c.max_frame_bytes);
  EXPECT_EQ(l.max_send_queue_bytes, c.max_send_queue_bytes);
  EXPECT_EQ(l.idle_timeout_ms, c.idle_timeout_ms);
}

TEST(ServerConfig, ParsesKeyValueLinesWithComments) {
  ServerConfig c;
  const Status parsed = ParseServerConfigText(
      "# limits for a test\n"
      "\n"
      "  max_chunks_in_flight = 3   # tight\n"
      "max_send_queue_bytes=65536\r\n"
      "host = 0.0.0.0\n"
      "worker_threads = 2\n",
      &c);
  ASSERT_TRUE(parsed) << parsed.error();
  EXPECT_EQ(c.max_chunks_in_flight, 3u);
  EXPECT_EQ(c.max_send_queue_bytes, 65536u);
  EXPECT_EQ(c.host, "0.0.0.0");
  EXPECT_EQ(WorkerThreads(c), 2u);
  EXPECT_EQ(c.max_frame_bytes, 64u * 1024u);  // untouched
}

TEST(ServerConfig, ErrorsNameTheLine) {
  const struct {
    const char* text;
    const char* error;
  } cases[] = {
      {"port = 1\nbogus = 3\n", "line 2: unknown key 'bogus'"},
      {"\n\nport = 70000\n", "line 3: bad value for port: 70000 is outside [0, 65535]"},
      {"port = 12ab\n", "line 1: bad value for port: '12ab' is not a whole number"},
      {"port = -1\n", "line 1: bad value for port: '-1' is not a whole number"},
      {"port =\n", "line 1: bad value for port: '' is not a whole number"},
      {"max_chunks_in_flight = 0\n",
       "line 1: bad value for max_chunks_in_flight: 0 is outside [1, 65536]"},
      {"# ok\nport 7777\n", "line 2: expected 'key = value'"},
      {"port = 1\nport = 2\n", "line 2: key 'port' set twice"},
      {"host =  \n", "line 1: bad value for host: expected 1..255 characters"},
  };
  for (const auto& t : cases) {
    ServerConfig c;
    const Status parsed = ParseServerConfigText(t.text, &c);
    ASSERT_FALSE(parsed) << t.text;
    EXPECT_EQ(parsed.error(), t.error);
  }
}

TEST(ServerConfig, FlagsOverrideTheFile) {
  const std::filesystem::path dir = CAVE_TEST_TMPDIR;
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "server_config_test.conf").string();
  {
    std::ofstream f(path);
    f << "cache_mb = 64\nport = 9000\n";
  }
  ServerConfig c;
  const Status loaded = LoadServerConfigFile(path, &c);
  ASSERT_TRUE(loaded) << loaded.error();
  EXPECT_EQ(c.cache_mb, 64u);
  const Status set = SetServerConfigValue("port", "0", &c);  // as --port 0
  ASSERT_TRUE(set) << set.error();
  EXPECT_EQ(c.port, 0u);
  EXPECT_EQ(c.cache_mb, 64u);
}

TEST(ServerConfig, FileErrorsStartWithThePath) {
  ServerConfig c;
  const Status missing = LoadServerConfigFile("/nonexistent/cave.conf", &c);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), "/nonexistent/cave.conf: cannot open");
  const std::filesystem::path dir = CAVE_TEST_TMPDIR;
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "server_config_bad.conf").string();
  {
    std::ofstream f(path);
    f << "idle_timeout_ms = 5\n";
  }
  const Status bad = LoadServerConfigFile(path, &c);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(),
            path + ": line 1: bad value for idle_timeout_ms: 5 is outside [10, 3600000]");
}

}  // namespace
}  // namespace cave
