#include "server/scheduler.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace cave {

Scheduler::Scheduler(ChunkCache* cache, int threads) : cache_(cache) {
  assert(threads >= 1);
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

Scheduler::~Scheduler() {
  Stop();
}

bool Scheduler::Later(const Queued& a, const Queued& b) {
  if (a.job.priority != b.job.priority) return a.job.priority > b.job.priority;
  return a.sequence > b.sequence;
}

void Scheduler::Submit(ChunkJob job) {
  assert(job.cancelled && job.done);
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    std::vector<Queued>& q = queues_[job.connection];
    if (q.empty()) turns_.push_back(job.connection);
    q.push_back({std::move(job), sequence_++});
    std::push_heap(q.begin(), q.end(), Later);
    ++queued_;
  }
  wake_.notify_one();
}

void Scheduler::Sweep(uint64_t connection) {
  std::vector<ChunkJob> dropped;
  {
    std::lock_guard lock(mutex_);
    auto it = queues_.find(connection);
    if (it == queues_.end()) return;
    std::vector<Queued>& q = it->second;
    const auto keep = std::partition(q.begin(), q.end(), [](const Queued& e) {
      return !e.job.cancelled->load(std::memory_order_acquire);
    });
    for (auto e = keep; e != q.end(); ++e) dropped.push_back(std::move(e->job));
    q.erase(keep, q.end());
    std::make_heap(q.begin(), q.end(), Later);
    queued_ -= dropped.size();
    if (q.empty()) {
      queues_.erase(it);
      turns_.erase(std::find(turns_.begin(), turns_.end(), connection));
    }
  }
  for (ChunkJob& j : dropped) j.done(nullptr);
}

void Scheduler::Work() {
  for (;;) {
    std::vector<ChunkJob> skipped;
    ChunkJob job;
    bool have = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !turns_.empty(); });
      if (stopping_) return;
      // The connection whose turn it is: skip its cancelled jobs, take its first live
      // one, then it goes to the back of the line (if it has more).
      while (!have && !turns_.empty()) {
        const uint64_t connection = turns_.front();
        turns_.pop_front();
        std::vector<Queued>& q = queues_[connection];
        while (!q.empty()) {
          std::pop_heap(q.begin(), q.end(), Later);
          ChunkJob next = std::move(q.back().job);
          q.pop_back();
          --queued_;
          if (next.cancelled->load(std::memory_order_acquire)) {
            skipped.push_back(std::move(next));
            continue;
          }
          job = std::move(next);
          have = true;
          break;
        }
        if (q.empty()) {
          queues_.erase(connection);
        } else {
          turns_.push_back(connection);
        }
      }
    }
    for (ChunkJob& j : skipped) j.done(nullptr);
    if (have) {
      running_.fetch_add(1, std::memory_order_relaxed);
      cache_->Get({job.key, job.encoding, job.coarser_mask}, std::move(job.done));
      running_.fetch_sub(1, std::memory_order_relaxed);
    }
  }
}

void Scheduler::Stop() {
  std::map<uint64_t, std::vector<Queued>> left;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    left.swap(queues_);
    turns_.clear();
    queued_ = 0;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  for (auto& [connection, q] : left) {
    for (Queued& e : q) e.job.done(nullptr);
  }
}

size_t Scheduler::queued() const {
  std::lock_guard lock(mutex_);
  return queued_;
}

}  // namespace cave
