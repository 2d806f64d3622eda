#include "server/session_registry.h"

#include <vector>

namespace cave {
namespace {

// Live sessions of `sessions`, collected under the caller's lock so that they can be
// called without it.
std::vector<std::shared_ptr<RegisteredSession>> LiveSessions(
    const std::map<uint64_t, std::weak_ptr<RegisteredSession>>& sessions) {
  std::vector<std::shared_ptr<RegisteredSession>> out;
  for (const auto& [id, weak] : sessions) {
    if (auto s = weak.lock()) out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

SessionRegistry::SessionRegistry(uint32_t max_sessions, ServerStats* stats)
    : max_(max_sessions), stats_(stats) {}

bool SessionRegistry::Admit(const std::shared_ptr<RegisteredSession>& session) {
  std::lock_guard lock(mutex_);
  if (sessions_.size() >= max_) {
    stats_->connections_rejected.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  sessions_.emplace(session->id(), session);
  stats_->connections_accepted.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void SessionRegistry::Remove(uint64_t id) {
  std::lock_guard lock(mutex_);
  sessions_.erase(id);
}

void SessionRegistry::ShutdownAll() {
  std::vector<std::shared_ptr<RegisteredSession>> live;
  {
    std::lock_guard lock(mutex_);
    live = LiveSessions(sessions_);
  }
  for (auto& s : live) s->BeginShutdown();
}

void SessionRegistry::AbortAll() {
  std::vector<std::shared_ptr<RegisteredSession>> live;
  {
    std::lock_guard lock(mutex_);
    live = LiveSessions(sessions_);
  }
  for (auto& s : live) s->Abort();
}

size_t SessionRegistry::live() const {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

}  // namespace cave
