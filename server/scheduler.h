// The generation worker pool: chunk jobs from every connection, run nearest-first.
//
// Order: connections take turns (round-robin over the connections with queued jobs, so
// a client asking for 4096 chunks cannot starve one asking for 10); within one
// connection the job of lowest priority (distance to the focus) runs first, ties in
// submission order. A job whose cancel flag is set when a worker reaches it is skipped
// without generating (done(nullptr)), without using up its connection's turn. Another
// request's job for the same chunk is independent and still runs (and, if the chunk is
// already generating, joins that generation in the cache: ChunkCache::Get).
//
// Workers are the only threads that generate: I/O threads only Submit.
//
// Thread safety: Submit and Sweep from any thread; Stop from one (not a worker).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "server/chunk_cache.h"
#include "server/chunk_job.h"

namespace cave {

class Scheduler : public ChunkSource {
 public:
  // Starts `threads` (>= 1) workers that fetch chunks through *cache (which must outlive
  // the scheduler).
  Scheduler(ChunkCache* cache, int threads);
  // Stop().
  ~Scheduler() override;

  void Submit(ChunkJob job) override;
  void Sweep(uint64_t connection) override;

  // Lets the running jobs finish, calls done(nullptr) for the queued ones, joins the
  // workers. Later Submits drop their job unrun (done is destroyed, not called: the
  // server stops the scheduler last, when nobody waits). Idempotent.
  void Stop();

  // Jobs queued and not yet started.
  size_t queued() const;
  // Jobs a worker is running now (generating, or waiting on the cache).
  size_t running() const { return running_.load(std::memory_order_relaxed); }

 private:
  struct Queued {
    ChunkJob job;
    uint64_t sequence;
  };
  // Heap order: std::push_heap keeps the "largest" on top, so larger means later.
  static bool Later(const Queued& a, const Queued& b);
  void Work();

  ChunkCache* cache_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<uint64_t, std::vector<Queued>> queues_;  // per connection, a heap by Later
  std::deque<uint64_t> turns_;                      // connections with queued jobs, in turn
  uint64_t sequence_ = 0;
  size_t queued_ = 0;
  std::atomic<size_t> running_{0};
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace cave
