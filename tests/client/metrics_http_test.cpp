// cave-server's HTTP listener (--http-port) as a program: /metrics passes `promtool
// check metrics` after real traffic and agrees with the final stats line, /readyz
// turns 503 on SIGTERM while the listener still answers, the routes answer what they
// should, and --log-format json gives one JSON object per line with the connection
// events. promtool comes from Debian's prometheus package (scripts/install-deps.sh):
// without it the test fails, it is not skipped.
#include <signal.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/client/http_get.h"
#include "tests/client/metrics_workload.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"
#include "tests/common/base/failure_reason.h"

namespace cave::test {
namespace {

// `promtool check metrics` on `exposition`: its exit code and output.
ProgramResult Promtool(const std::string& exposition) {
  const std::string file = TestFile("scrape.prom");
  std::ofstream(file) << exposition;
  return RunProgram({"/bin/sh", "-c", "exec promtool check metrics < '" + file + "' 2>&1"},
                    milliseconds(30000), TestFile("promtool.err"));
}

TEST(MetricsHttp, PromtoolAcceptsAScrapeAfterAFetchAndALoadRun) {
  ASSERT_EQ(std::system("command -v promtool >/dev/null"), 0)
      << "promtool is missing: run scripts/install-deps.sh (Debian package prometheus)";
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2", "--http-port", "0"}, &error)) << error;
  ASSERT_NE(server.http_port(), 0);
  RunWorkload(server);
  const std::string scrape = WaitQuiet(server.http_port());
  ASSERT_FALSE(scrape.empty()) << "the server did not become quiet";

  const ProgramResult check = Promtool(scrape);
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_EQ(check.out, "") << "promtool's lint found problems";
  // The scrape saw the traffic.
  EXPECT_GT(SampleValue(scrape, "cave_chunks_generated_total").value_or(0), 0);
  EXPECT_GT(SampleValue(scrape, "cave_cache_hits_total").value_or(0), 0);
  EXPECT_GT(SampleValue(scrape, "cave_region_latency_seconds_count").value_or(0), 1);
  EXPECT_GT(SampleValue(scrape, "cave_chunk_encode_seconds_count").value_or(0), 0);
  EXPECT_GT(SampleValue(scrape, "cave_requests_total{kind=\"hello\"}").value_or(0), 2);

  // And it agrees with the server's own final accounting.
  const ServerProcess::Stopped stopped = server.Stop();
  ASSERT_EQ(stopped.exit_code, 0);
  ASSERT_TRUE(stopped.stats.is_object());
  const nlohmann::json& s = stopped.stats;
  EXPECT_EQ(SampleValue(scrape, "cave_chunks_generated_total"),
            s["chunks_generated"].get<double>());
  EXPECT_EQ(SampleValue(scrape, "cave_chunks_sent_total"), s["chunks_sent"].get<double>());
  EXPECT_EQ(SampleValue(scrape, "cave_cache_hits_total"), s["cache_hits"].get<double>());
  EXPECT_EQ(SampleValue(scrape, "cave_connections_accepted_total"),
            s["connections_accepted"].get<double>());
  EXPECT_EQ(SampleValue(scrape, "cave_region_latency_seconds_count"),
            s["region_latency_seconds"]["count"].get<double>());
}

TEST(MetricsHttp, PromtoolRejectsABrokenExposition) {
  // The check above can fail: a counter without _total and a sample outside its
  // family are lint errors.
  const ProgramResult check = Promtool(
      "# HELP cave_things Things.\n# TYPE cave_things counter\ncave_things 1\n"
      "# HELP cave_other Other.\n# TYPE cave_other gauge\ncave_things 2\n");
  EXPECT_NE(check.exit_code, 0) << check.out;
}

TEST(MetricsHttp, RoutesAnswerWhatTheyShould) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1", "--http-port", "0"}, &error)) << error;
  const uint16_t http = server.http_port();
  const HttpResponse health = HttpGet(http, "/healthz");
  EXPECT_EQ(health.status, 200) << health.error;
  EXPECT_EQ(health.body, "ok\n");
  const HttpResponse ready = HttpGet(http, "/readyz");
  EXPECT_EQ(ready.status, 200) << ready.error;
  EXPECT_EQ(ready.body, "ready\n");
  const HttpResponse metrics = HttpGet(http, "/metrics");
  EXPECT_EQ(metrics.status, 200) << metrics.error;
  EXPECT_NE(metrics.headers.find("Content-Type: text/plain; version=0.0.4"), std::string::npos)
      << metrics.headers;
  EXPECT_NE(metrics.body.find("cave_build_info{"), std::string::npos);
  // "/" is the browser viewer (the build's bundle, the default --web-root).
  const HttpResponse page = HttpGet(http, "/");
  EXPECT_EQ(page.status, 200) << page.error;
  EXPECT_NE(page.body.find("viewer.js"), std::string::npos);
  EXPECT_EQ(HttpGet(http, "/metrics/extra").status, 404);
  EXPECT_EQ(HttpRequest(http, "POST", "/metrics").status, 405);
  const HttpResponse head = HttpRequest(http, "HEAD", "/metrics");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.body, "");
  EXPECT_EQ(server.Stop().exit_code, 0);
}

TEST(MetricsHttp, NoListenerUnlessAsked) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1"}, &error)) << error;
  EXPECT_EQ(server.http_port(), 0);
  EXPECT_EQ(server.Log().find("http"), std::string::npos) << server.Log();
  EXPECT_EQ(server.Stop().exit_code, 0);
}

TEST(MetricsHttp, ReadyzTurns503OnSigtermBeforeTheListenerCloses) {
  // A client that never closes keeps the drain going for close_timeout_ms: the window
  // in which the listener must still answer, and answer 503.
  const std::string config = TestFile("drain.conf");
  std::ofstream(config) << "close_timeout_ms = 4000\ndrain_timeout_ms = 4000\n";
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1", "--http-port", "0", "--config", config}, &error))
      << error;
  const uint16_t http = server.http_port();
  StreamClient client;
  ASSERT_TRUE(ConnectAndHello(&client, server.port(), &error)) << error;
  ASSERT_EQ(HttpGet(http, "/readyz").status, 200);

  server.Terminate();
  HttpResponse ready;
  const auto deadline = Clock::now() + milliseconds(3000);
  do {
    ready = HttpGet(http, "/readyz");
  } while (ready.status == 200 && Clock::now() < deadline);
  EXPECT_EQ(ready.status, 503) << ready.error;
  EXPECT_EQ(ready.body, "draining\n");
  EXPECT_FALSE(server.Exited()) << "the server stopped before its listener was seen draining";
  EXPECT_EQ(HttpGet(http, "/healthz").status, 200);  // alive: do not restart a draining pod
  const HttpResponse metrics = HttpGet(http, "/metrics");
  EXPECT_EQ(SampleValue(metrics.body, "cave_draining"), 1.0);
  EXPECT_EQ(SampleValue(metrics.body, "cave_connections_open"), 1.0);

  client.Close();
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0);
  // Once the server is gone, so is the listener.
  EXPECT_EQ(HttpGet(http, "/healthz", milliseconds(2000)).status, 0);
}

TEST(MetricsHttp, BadFramesAreCountedByReason) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1", "--http-port", "0"}, &error)) << error;
  struct Case {
    std::string bytes, reason;
    bool shutdown;  // end the stream after the bytes
  };
  const Case cases[] = {
      {std::string(1, '\0'), "zero_length", false},
      {std::string(11, '\xff'), "bad_length", false},
      {"\x80\x80\x40", "too_large", false},   // a 1 MiB frame announced; the cap is 64 KiB
      {"\x02\xff\xff", "unparsable", false},  // field 31 of wire type 7 does not exist
      {std::string("\x05") + "ab", "truncated", true},
  };
  for (const Case& c : cases) {
    StreamClient client;
    ASSERT_TRUE(ConnectAndHello(&client, server.port(), &error)) << error;
    ASSERT_EQ(testing::FailureReason(client.SendBytes(c.bytes, kMessageTimeout)), "");
    if (c.shutdown) client.ShutdownSend();
    const StreamClient::Received r = client.Receive(kMessageTimeout);
    EXPECT_TRUE(std::holds_alternative<p::Error>(r.message)) << c.reason << ": " << Describe(r);
  }
  const std::string scrape = HttpGet(server.http_port(), "/metrics").body;
  for (const Case& c : cases) {
    EXPECT_EQ(SampleValue(scrape, "cave_bad_frames_total{reason=\"" + c.reason + "\"}"), 1.0)
        << c.reason;
  }
  EXPECT_EQ(SampleValue(scrape, "cave_errors_total{code=\"bad_frame\"}"), 3.0);
  EXPECT_EQ(SampleValue(scrape, "cave_errors_total{code=\"frame_too_large\"}"), 1.0);
  EXPECT_EQ(SampleValue(scrape, "cave_errors_total{code=\"bad_message\"}"), 1.0);
  EXPECT_EQ(server.Stop().exit_code, 0);
}

TEST(MetricsHttp, JsonLogsAreOneObjectPerLineWithConnectionTotals) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(
      server.Start({"--threads", "2", "--log-format", "json", "--log-level", "debug"}, &error))
      << error;
  StreamClient client;
  const auto info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  client.Close();
  const glm::dvec3 lo = info->spawn - glm::dvec3(8, 8, 8), hi = info->spawn + glm::dvec3(8, 8, 8);
  const FetchRun fetch = RunFetch(server.address(), lo, hi, "fetch");
  ASSERT_EQ(fetch.exit_code, 0) << fetch.err;
  ASSERT_EQ(server.Stop().exit_code, 0);

  std::istringstream log(server.Log());
  std::string line;
  int lines = 0, opened = 0, closed_with_chunks = 0, requests_done = 0;
  while (std::getline(log, line)) {
    ++lines;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_TRUE(j.is_object()) << "not a JSON object: " << line;
    EXPECT_TRUE(j.contains("time") && j.contains("level") && j.contains("msg")) << line;
    const std::string event = j.value("event", "");
    if (event == "connection_opened") ++opened;
    if (event == "connection_closed" && j.value("chunks_sent", 0) == fetch.stats["chunks"]) {
      EXPECT_GT(j["bytes_out"].get<uint64_t>(), 0u);
      EXPECT_EQ(j["requests"], 1);
      ++closed_with_chunks;
    }
    if (event == "request_done") {
      EXPECT_EQ(j["level"], "debug");
      ++requests_done;
    }
  }
  EXPECT_GT(lines, 3);
  EXPECT_EQ(opened, 2);  // the handshake above and the fetch
  EXPECT_EQ(closed_with_chunks, 1);
  EXPECT_EQ(requests_done, 1);
}

}  // namespace
}  // namespace cave::test
