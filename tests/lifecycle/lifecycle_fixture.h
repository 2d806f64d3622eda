// Shared parts of the lifecycle tests: a server started with a short idle timeout, the
// handshake and request messages built from the generated classes, and the checks on
// what the server process is left with afterwards (sockets, descriptors, CPU).
//
// Thread safety: the helpers are pure or per-connection; a fixture belongs to its test.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

#include "cave/protocol.pb.h"
#include "tests/client/server_process.h"
#include "tests/lifecycle/raw_connection.h"

namespace cave::test {

// Short enough that "idle within one idle timeout" is seconds, long enough that a
// loaded two-core machine under ASan does not time out a well-behaved exchange.
inline constexpr uint32_t kIdleTimeoutMs = 3000;
inline constexpr std::chrono::milliseconds kReceiveTimeout{20000};

pb::ClientMessage HelloMessage(const std::string& name = "lifecycle test");
pb::ClientMessage BoxMessage(uint32_t id, const glm::dvec3& lo, const glm::dvec3& hi);
pb::ClientMessage SphereMessage(uint32_t id, const glm::dvec3& centre, double radius);
pb::ClientMessage CancelMessage(uint32_t id);
pb::ClientMessage PingMessage(uint64_t nonce);

glm::dvec3 ToVec(const pb::Vec3& v);

// Writes a server config file with `idle_timeout_ms = kIdleTimeoutMs` (plus `extra`
// lines) and returns its path.
std::string WriteConfig(const std::string& extra = "");

// Connects and says Hello; the WorldInfo, or false with *error.
bool Handshake(RawConnection* c, uint16_t port, pb::WorldInfo* info, std::string* error);

// What the server process holds once its connections are gone.
struct Leftovers {
  int close_wait = -1;  // sockets in CLOSE-WAIT
  int fds = -1;         // open descriptors
};

// Polls `pid` for up to `timeout` until it has no CLOSE-WAIT socket and at most
// `baseline_fds` descriptors; returns the last reading.
Leftovers WaitForCleanup(pid_t pid, int baseline_fds, std::chrono::milliseconds timeout);

// CPU seconds `pid` uses over `window`.
double CpuOver(pid_t pid, std::chrono::milliseconds window);

}  // namespace cave::test
