// A real Prometheus (Debian's prometheus package, scripts/install-deps.sh) scrapes
// cave-server's /metrics on loopback, and what its HTTP API answers equals the
// server's own final `stats {...}` line: the chunks-generated counter and the
// region-latency histogram's count and sum; and it accepts every query of the Grafana
// dashboard. Without prometheus installed the test fails; it is not skipped. Every wait
// is bounded (the test takes about 10 s).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/client/http_get.h"
#include "tests/client/metrics_workload.h"
#include "tests/client/server_process.h"

namespace cave::test {
namespace {

// A port the kernel reports free on 127.0.0.1 now (Prometheus binds it a moment
// later; losing that race fails the start, which is retried).
uint16_t FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  uint16_t port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  if (fd >= 0) ::close(fd);
  return port;
}

// Prometheus as a child process on 127.0.0.1 with a fresh data directory, scraping
// the `cave` job at `target` every second.
class Prometheus {
 public:
  ~Prometheus() {
    if (!process_) return;
    process_->Signal(SIGTERM);
    if (!process_->Wait(milliseconds(10000))) process_->Kill();
  }

  bool Start(const std::string& target, std::string* error) {
    const std::string dir = TestFile("prometheus");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir + "/data");
    const std::string config = dir + "/prometheus.yml";
    std::ofstream(config) << "global:\n  scrape_interval: 1s\n  scrape_timeout: 1s\n"
                             "scrape_configs:\n  - job_name: cave\n    static_configs:\n"
                             "      - targets: ['"
                          << target << "']\n";
    for (int attempt = 0; attempt < 3; ++attempt) {
      port_ = FreePort();
      process_ = std::make_unique<ChildProcess>();
      if (!process_->Start({"/usr/bin/prometheus", "--config.file=" + config,
                            "--storage.tsdb.path=" + dir + "/data",
                            "--web.listen-address=127.0.0.1:" + std::to_string(port_)},
                           dir + "/prometheus.log", error)) {
        process_.reset();
        return false;
      }
      // Ready when its own readiness endpoint says so (it starts in about a second).
      const auto deadline = Clock::now() + milliseconds(30000);
      while (Clock::now() < deadline && !process_->Wait(milliseconds(0))) {
        if (HttpGet(port_, "/-/ready", milliseconds(1000)).status == 200) return true;
        std::this_thread::sleep_for(milliseconds(100));
      }
      process_.reset();  // killed and reaped
    }
    *error = "prometheus did not become ready; its log:\n" + ReadFile(dir + "/prometheus.log");
    return false;
  }

  // The answer of the instant query `promql`, or null with *error if Prometheus did
  // not answer "success" (a syntax error, say).
  nlohmann::json Answer(const std::string& promql, std::string* error) {
    const HttpResponse r = HttpGet(port_, "/api/v1/query?query=" + UrlEncode(promql));
    nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
    if (r.status != 200 || !j.is_object() || j.value("status", "") != "success") {
      *error =
          "query '" + promql + "': HTTP " + std::to_string(r.status) + " " + r.error + " " + r.body;
      return nullptr;
    }
    return j;
  }

  // The value of the instant query `promql` (one series expected), or NaN with *error.
  double Query(const std::string& promql, std::string* error) {
    const nlohmann::json j = Answer(promql, error);
    if (j.is_null()) return std::nan("");
    const nlohmann::json& result = j["data"]["result"];
    if (!result.is_array() || result.size() != 1) {
      *error = "query '" + promql + "': expected one series, got " + result.dump();
      return std::nan("");
    }
    // Values come as [timestamp, "text"], the text exact (Go's shortest round trip).
    return std::stod(result[0]["value"][1].get<std::string>());
  }

 private:
  std::unique_ptr<ChildProcess> process_;
  uint16_t port_ = 0;
};

TEST(PrometheusScrape, ApiAgreesWithTheServersFinalStats) {
  ASSERT_EQ(::access("/usr/bin/prometheus", X_OK), 0)
      << "prometheus is missing: run scripts/install-deps.sh (Debian package prometheus)";
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2", "--http-port", "0"}, &error)) << error;
  RunWorkload(server);
  // From here the counters stand still, so any scrape sees their final values.
  ASSERT_FALSE(WaitQuiet(server.http_port()).empty()) << "the server did not become quiet";

  Prometheus prometheus;
  ASSERT_TRUE(prometheus.Start("127.0.0.1:" + std::to_string(server.http_port()), &error)) << error;
  // Wait for a successful scrape of the target.
  double up = 0;
  const auto deadline = Clock::now() + milliseconds(30000);
  while (Clock::now() < deadline) {
    std::string ignored;
    up = prometheus.Query("up{job=\"cave\"}", &ignored);
    if (up == 1) break;
    std::this_thread::sleep_for(milliseconds(200));
  }
  ASSERT_EQ(up, 1) << "no successful scrape within 30 s";

  const double generated = prometheus.Query("cave_chunks_generated_total{job=\"cave\"}", &error);
  ASSERT_FALSE(std::isnan(generated)) << error;
  const double count = prometheus.Query("cave_region_latency_seconds_count{job=\"cave\"}", &error);
  ASSERT_FALSE(std::isnan(count)) << error;
  const double sum = prometheus.Query("cave_region_latency_seconds_sum{job=\"cave\"}", &error);
  ASSERT_FALSE(std::isnan(sum)) << error;
  const double inf =
      prometheus.Query("cave_region_latency_seconds_bucket{job=\"cave\",le=\"+Inf\"}", &error);
  ASSERT_FALSE(std::isnan(inf)) << error;
  // The histogram is usable as one: a median exists within the bucket range.
  const double p50 = prometheus.Query(
      "histogram_quantile(0.5, cave_region_latency_seconds_bucket{job=\"cave\"})", &error);
  ASSERT_FALSE(std::isnan(p50)) << error;
  EXPECT_GT(p50, 0);
  EXPECT_LE(p50, 120);

  // Every query of the Grafana dashboard (docker/grafana/dashboards) is valid PromQL
  // for this Prometheus (Grafana's $__rate_interval becomes a literal range).
  const nlohmann::json dashboard = nlohmann::json::parse(
      ReadFile(std::string(CAVE_DOCKER_DIR) + "/grafana/dashboards/cave.json"), nullptr, false);
  ASSERT_TRUE(dashboard.is_object());
  int queries = 0;
  for (const auto& panel : dashboard["panels"]) {
    for (const auto& target : panel["targets"]) {
      std::string expr = target["expr"];
      for (size_t at; (at = expr.find("$__rate_interval")) != std::string::npos;) {
        expr.replace(at, 16, "1m");
      }
      EXPECT_FALSE(prometheus.Answer(expr, &error).is_null()) << panel["title"] << ": " << error;
      ++queries;
    }
  }
  EXPECT_GE(queries, 20);

  const ServerProcess::Stopped stopped = server.Stop();
  ASSERT_EQ(stopped.exit_code, 0);
  ASSERT_TRUE(stopped.stats.is_object());
  const nlohmann::json& s = stopped.stats;
  EXPECT_GT(generated, 0);
  EXPECT_EQ(generated, s["chunks_generated"].get<double>());
  EXPECT_GT(count, 1);
  EXPECT_EQ(count, s["region_latency_seconds"]["count"].get<double>());
  EXPECT_EQ(inf, count);
  EXPECT_DOUBLE_EQ(sum, s["region_latency_seconds"]["sum"].get<double>());
}

}  // namespace
}  // namespace cave::test
