#include "client/health_command.h"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <variant>

#include "client/cli_args.h"
#include "client/net/stream_client.h"

namespace cave {
namespace {

namespace p = protocol;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// 2 s: a Pong comes from the server's I/O threads, which never generate, so even a
// replica whose workers are saturated answers in milliseconds; 2 s leaves room for a
// loaded machine and still lets a probe period of a few seconds notice a hung server.
constexpr int kDefaultTimeoutMs = 2000;
// Ten minutes: anything longer is not a health check.
constexpr int kMaxTimeoutMs = 600000;

int Usage(const std::string& message) {
  std::fprintf(stderr, "cave-client health: %s\n", message.c_str());
  return 2;
}

int Unhealthy(const std::string& server, const std::string& reason) {
  std::fprintf(stderr, "cave-client health: %s: %s\n", server.c_str(), reason.c_str());
  return 1;
}

// What a message is, for "expected X, got Y" reasons.
std::string Describe(const p::ServerMessage& m) {
  if (const auto* e = std::get_if<p::Error>(&m)) {
    return std::string("Error ") + p::ErrorCodeName(e->code) + (e->fatal ? " (fatal)" : "") + ": " +
           e->message;
  }
  if (const auto* g = std::get_if<p::Goodbye>(&m)) return "Goodbye: " + g->reason;
  if (std::holds_alternative<p::WorldInfo>(m)) return "WorldInfo";
  if (std::holds_alternative<p::ChunkData>(m)) return "Chunk";
  if (std::holds_alternative<p::RegionComplete>(m)) return "RegionComplete";
  return "Pong";
}

// The time left until `deadline`, at least 1 ms so that a step past the deadline still
// reports its own timeout rather than a zero wait.
milliseconds Left(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now());
  return left.count() > 0 ? left : milliseconds(1);
}

}  // namespace

int RunHealthCommand(int argc, char** argv, int first) {
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server (required)");
  args.AddValue("timeout-ms", "deadline for the whole check in milliseconds (2000)");
  args.AddSwitch("help", "show this help");
  if (const Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Usage(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client health --server HOST:PORT [FLAGS]\n\n%s", args.Help().c_str());
    return 0;
  }
  const auto server = args.Value("server");
  if (!server) return Usage("--server HOST:PORT is required");
  const Expected<HostPort> address = ParseHostPort(*server);
  if (!address) return Usage(address.error());
  const Expected<int> timeout_ms_flag = args.GetInt("timeout-ms", kDefaultTimeoutMs);
  if (!timeout_ms_flag) return Usage(timeout_ms_flag.error());
  const int timeout_ms = *timeout_ms_flag;
  if (timeout_ms < 1 || timeout_ms > kMaxTimeoutMs) {
    return Usage("--timeout-ms must be in [1, " + std::to_string(kMaxTimeoutMs) + "]");
  }
  const auto deadline = Clock::now() + milliseconds(timeout_ms);

  StreamClient client;
  if (const Status connected = client.Connect(address->host, address->port, Left(deadline));
      !connected) {
    return Unhealthy(*server, connected.error());
  }
  if (const Status sent =
          client.Send(p::Hello{p::kProtocolVersion, "cave-client health"}, Left(deadline));
      !sent) {
    return Unhealthy(*server, "sending Hello: " + sent.error());
  }
  StreamClient::Received r = client.Receive(Left(deadline));
  if (r.status != StreamClient::Status::kOk) return Unhealthy(*server, "no WorldInfo: " + r.error);
  const auto* info = std::get_if<p::WorldInfo>(&r.message);
  if (!info) return Unhealthy(*server, "expected WorldInfo, got " + Describe(r.message));
  if (info->protocol_version != p::kProtocolVersion) {
    return Unhealthy(*server, "protocol version " + std::to_string(info->protocol_version) +
                                  ", this client speaks " + std::to_string(p::kProtocolVersion));
  }
  const std::string world_name = info->world_name;
  const uint32_t generator = info->generator_version;

  // A nonce that differs between runs, so that a Pong cannot be a stale or canned
  // answer; the clock suffices (nothing here needs unpredictability).
  const uint64_t nonce = static_cast<uint64_t>(Clock::now().time_since_epoch().count()) | 1;
  if (const Status sent = client.Send(p::Ping{nonce}, Left(deadline)); !sent) {
    return Unhealthy(*server, "sending Ping: " + sent.error());
  }
  r = client.Receive(Left(deadline));
  if (r.status != StreamClient::Status::kOk) return Unhealthy(*server, "no Pong: " + r.error);
  const auto* pong = std::get_if<p::Pong>(&r.message);
  if (!pong) return Unhealthy(*server, "expected Pong, got " + Describe(r.message));
  if (pong->nonce != nonce) return Unhealthy(*server, "Pong carries another nonce");
  if (Clock::now() > deadline) {
    return Unhealthy(*server, "answered after the " + std::to_string(timeout_ms) + " ms deadline");
  }
  client.Close();
  std::printf("ok %s generator %u\n", world_name.c_str(), static_cast<unsigned>(generator));
  return 0;
}

}  // namespace cave
