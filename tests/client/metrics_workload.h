// Shared by the metrics integration tests: a workload that touches every part of the
// server (a fetch around spawn, then a short `cave-client load` run), a wait until the
// server is quiet, and reading one sample out of a /metrics scrape.
//
// Thread safety: free functions, one test thread.
#pragma once

#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/client/http_get.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"

namespace cave::test {

// The value of the sample `series` (a name with its labels exactly as the server
// writes them, e.g. `cave_requests_total{kind="hello"}`), or std::nullopt.
inline std::optional<double> SampleValue(const std::string& exposition, const std::string& series) {
  std::istringstream in(exposition);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() > series.size() && line.compare(0, series.size(), series) == 0 &&
        line[series.size()] == ' ') {
      return std::stod(line.substr(series.size() + 1));
    }
  }
  return std::nullopt;
}

// A fetch of the box around spawn (2 x 2 x 2 chunks at least, cold), then `cave-client
// load` with 2 walking clients for 2 s: generations, cache hits, requests of every
// kind the clients send, completed regions.
inline void RunWorkload(const ServerProcess& server) {
  std::string error;
  StreamClient client;
  const auto info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  client.Close();
  const glm::dvec3 lo = info->spawn - glm::dvec3(12, 8, 12),
                   hi = info->spawn + glm::dvec3(12, 8, 12);
  ExpectFetchSucceeds(server.address(), lo, hi, "fetch");
  const ProgramResult load =
      RunProgram({CAVE_CLIENT_BIN, "load", "--server", server.address(), "--clients", "2",
                  "--duration", "2", "--pattern", "walk", "--seed", "5", "--radius", "16"},
                 milliseconds(60000), TestFile("load.err"));
  ASSERT_EQ(load.exit_code, 0) << load.err;
}

// Waits (at most `timeout`) until the server has no connection and no chunk job left,
// so that its counters no longer move; returns the last scrape, or "" on timeout.
inline std::string WaitQuiet(uint16_t http_port, milliseconds timeout = milliseconds(20000)) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    const HttpResponse r = HttpGet(http_port, "/metrics");
    if (r.status == 200 && SampleValue(r.body, "cave_connections_open") == 0.0 &&
        SampleValue(r.body, "cave_jobs_queued") == 0.0 &&
        SampleValue(r.body, "cave_jobs_running") == 0.0) {
      return r.body;
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  return "";
}

}  // namespace cave::test
