// The live sessions: admission under max_connections, and the server's way to reach
// every session at shutdown.
//
// Thread safety: every method may be called from any thread (one mutex; it is never
// held while a session runs: BeginShutdown and Abort only post to the sessions'
// strands).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "server/server_stats.h"

namespace cave {

// What the registry needs of a session, whatever its transport (TCP: session.h,
// WebSocket: the same Session with Transport::kWebSocket).
class RegisteredSession {
 public:
  virtual ~RegisteredSession() = default;
  virtual uint64_t id() const = 0;
  // The server is stopping: Goodbye, finish the chunks in flight, close. Any thread.
  virtual void BeginShutdown() = 0;
  // Close now (the end of the server's drain). Any thread.
  virtual void Abort() = 0;
};

class SessionRegistry {
 public:
  // `stats` must outlive the registry; admitted and rejected sessions are counted there.
  SessionRegistry(uint32_t max_sessions, ServerStats* stats);

  // Adds the session if fewer than max_sessions are live and returns true; otherwise
  // returns false (the caller starts it as rejected: SERVER_FULL).
  bool Admit(const std::shared_ptr<RegisteredSession>& session);
  // A fresh session id (ids of every transport share one sequence, for the logs).
  uint64_t NextId() { return next_id_.fetch_add(1, std::memory_order_relaxed) + 1; }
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
  std::map<uint64_t, std::weak_ptr<RegisteredSession>> sessions_;
  std::atomic<uint64_t> next_id_{0};
};

}  // namespace cave
