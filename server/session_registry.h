// The live sessions: admission under max_connections, and the server's way to reach
// every session at shutdown.
//
// Thread safety: every method may be called from any thread (one mutex; it is never
// held while a session runs: BeginShutdown and Abort only post to the sessions'
// strands).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "server/server_stats.h"

namespace cave {

class Session;

class SessionRegistry {
 public:
  // `stats` must outlive the registry; admitted and rejected sessions are counted there.
  SessionRegistry(uint32_t max_sessions, ServerStats* stats);

  // Adds the session if fewer than max_sessions are live and returns true; otherwise
  // returns false (the caller starts it as rejected: SERVER_FULL).
  bool Admit(const std::shared_ptr<Session>& session);
  // Forgets a session (closing or destroyed). Idempotent; unknown ids are ignored.
  void Remove(uint64_t id);

  // BeginShutdown on every live session.
  void ShutdownAll();
  // Abort on every live session.
  void AbortAll();

  size_t live() const;

 private:
  const uint32_t max_;
  ServerStats* stats_;
  mutable std::mutex mutex_;
  std::map<uint64_t, std::weak_ptr<Session>> sessions_;
};

}  // namespace cave
