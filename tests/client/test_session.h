// Helpers for the integration tests that speak the protocol themselves (on
// client/net/stream_client.h) or run `cave-client fetch` as a program.
//
// Thread safety: none needed (each test drives its own connections from its thread).
#pragma once

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "client/net/stream_client.h"
#include "common/protocol/messages.h"
#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"
#include "tests/client/server_process.h"

namespace cave::test {

namespace p = protocol;

// Generous for a loaded two-core machine under ASan; a healthy run takes milliseconds.
inline constexpr milliseconds kMessageTimeout{20000};

// The bytes StreamClient::Send puts on the wire for `message`.
inline std::string EncodeFrame(const p::ClientMessage& message) {
  std::string frame;
  AppendFrame(SerializeClientMessage(message), &frame);
  return frame;
}

// One line describing a receive result, for assertion messages.
inline std::string Describe(const StreamClient::Received& r) {
  switch (r.status) {
    case StreamClient::Status::kOk:
      break;
    case StreamClient::Status::kTimeout:
      return "timeout: " + r.error;
    case StreamClient::Status::kClosed:
      return "closed: " + r.error;
    default:
      return "failure: " + r.error;
  }
  if (const auto* e = std::get_if<p::Error>(&r.message)) {
    return std::string("Error ") + p::ErrorCodeName(e->code) + (e->fatal ? " fatal" : "") +
           " (request " + std::to_string(e->request_id) + "): " + e->message;
  }
  if (const auto* c = std::get_if<p::ChunkData>(&r.message)) {
    return "Chunk " + c->key.ToString() + " of request " + std::to_string(c->request_id);
  }
  if (const auto* c = std::get_if<p::RegionComplete>(&r.message)) {
    return "RegionComplete of request " + std::to_string(c->request_id) + " (" +
           std::to_string(c->chunks_sent) + " sent, " + std::to_string(c->chunks_skipped) +
           " skipped of " + std::to_string(c->chunks_total) + (c->cancelled ? ", cancelled)" : ")");
  }
  if (std::holds_alternative<p::WorldInfo>(r.message)) return "WorldInfo";
  if (std::holds_alternative<p::Pong>(r.message)) return "Pong";
  return "Goodbye";
}

// Connects to the test server on 127.0.0.1.
inline bool Connect(StreamClient* client, uint16_t port, std::string* error) {
  const Status connected = client->Connect("127.0.0.1", port, kMessageTimeout);
  if (!connected) *error = connected.error();
  return connected.has_value();
}

// Connects and completes the handshake; the server's WorldInfo, or std::nullopt with
// *error.
inline std::optional<p::WorldInfo> ConnectAndHello(StreamClient* client, uint16_t port,
                                                   std::string* error) {
  if (!Connect(client, port, error)) return std::nullopt;
  if (Status sent =
          client->Send(p::Hello{p::kProtocolVersion, "integration test"}, kMessageTimeout);
      !sent) {
    *error = sent.error();
    return std::nullopt;
  }
  const StreamClient::Received r = client->Receive(kMessageTimeout);
  const auto* info =
      r.status == StreamClient::Status::kOk ? std::get_if<p::WorldInfo>(&r.message) : nullptr;
  if (!info) {
    *error = "expected WorldInfo, got " + Describe(r);
    return std::nullopt;
  }
  return *info;
}

inline p::RegionRequest BoxRequest(uint32_t id, const glm::dvec3& lo, const glm::dvec3& hi) {
  p::RegionRequest r;
  r.request_id = id;
  r.kind = p::RegionRequest::Kind::kBox;
  r.box_min = lo;
  r.box_max = hi;
  return r;
}

// A command-line number that reads back as the same double.
inline std::string Num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// The command line `cave-client fetch --server ADDRESS --box ... --stats FILE --quiet`.
inline std::vector<std::string> FetchArgv(const std::string& address, const glm::dvec3& lo,
                                          const glm::dvec3& hi, const std::string& stats) {
  return {CAVE_CLIENT_BIN, "fetch",   "--server", address,   "--box",   Num(lo.x), Num(lo.y),
          Num(lo.z),       Num(hi.x), Num(hi.y),  Num(hi.z), "--stats", stats,     "--quiet"};
}

// Runs FetchArgv(...) plus `extra` (stats in TestFile(name + ".json"), stderr in
// TestFile(name + ".err")): its exit code (std::nullopt if it had to be killed), stats
// JSON and stderr.
struct FetchRun {
  std::optional<int> exit_code;
  nlohmann::json stats;  // null if none was written
  std::string err;
};
inline FetchRun RunFetch(const std::string& address, const glm::dvec3& lo, const glm::dvec3& hi,
                         const std::string& name, const std::vector<std::string>& extra = {},
                         milliseconds timeout = milliseconds(60000)) {
  const std::string stats = TestFile(name + ".json");
  std::remove(stats.c_str());
  std::vector<std::string> argv = FetchArgv(address, lo, hi, stats);
  argv.insert(argv.end(), extra.begin(), extra.end());
  const ProgramResult r = RunProgram(argv, timeout, TestFile(name + ".err"));
  FetchRun out{r.exit_code, nullptr, r.err};
  const std::string text = ReadFile(stats);
  if (!text.empty()) out.stats = nlohmann::json::parse(text, nullptr, false);
  return out;
}

// A well-formed client still gets a valid region: a fetch of `lo`..`hi` succeeds with
// every chunk checked and the region seamless.
inline void ExpectFetchSucceeds(const std::string& address, const glm::dvec3& lo,
                                const glm::dvec3& hi, const std::string& name) {
  const FetchRun f = RunFetch(address, lo, hi, name);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  ASSERT_TRUE(f.stats.is_object()) << f.err;
  EXPECT_TRUE(f.stats["ok"].get<bool>());
  EXPECT_TRUE(f.stats["seamless"].get<bool>());
  EXPECT_EQ(f.stats["hash_failures"], 0);
  EXPECT_GT(f.stats["chunks"].get<int>(), 0);
  EXPECT_EQ(f.stats["chunks"], f.stats["chunks_expected"]);
}

}  // namespace cave::test
