#include "server/scheduler.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>

namespace cave {
namespace {

using Clock = std::chrono::steady_clock;

// A cache whose generator records the order of generation and holds key (0, 0, 0) until
// Release(): while the only worker is held there, the test queues the jobs it orders.
class GatedCache {
 public:
  GatedCache()
      : cache(0, [this](const CacheKey& key) {
          const ChunkKey& k = key.chunk;
          std::unique_lock lock(mutex);
          if (k == ChunkKey{0, 0, 0}) {
            held = true;
            changed.notify_all();
            changed.wait_for(lock, std::chrono::seconds(5), [this] { return released; });
          }
          order.push_back(k);
          changed.notify_all();
          CachedChunk c;
          c.hash = static_cast<uint64_t>(k.x);
          return c;
        }) {}

  void WaitHeld() {
    std::unique_lock lock(mutex);
    changed.wait_for(lock, std::chrono::seconds(5), [this] { return held; });
  }
  void Release() {
    std::lock_guard lock(mutex);
    released = true;
    changed.notify_all();
  }
  // Waits (bounded) until n chunks were generated; returns their keys' x in order.
  std::vector<int> WaitOrder(size_t n) {
    std::unique_lock lock(mutex);
    changed.wait_for(lock, std::chrono::seconds(5), [&] { return order.size() >= n; });
    std::vector<int> xs;
    for (const ChunkKey& k : order) xs.push_back(k.x);
    return xs;
  }

  std::mutex mutex;
  std::condition_variable changed;
  bool held = false, released = false;
  std::vector<ChunkKey> order;
  ChunkCache cache;
};

CancelFlag Flag(bool set = false) {
  return std::make_shared<std::atomic<bool>>(set);
}

// Counts done() calls and whether they carried a chunk.
struct Results {
  std::mutex mutex;
  std::condition_variable changed;
  int chunks = 0, skipped = 0;
  ChunkCache::Done Callback() {
    return [this](std::shared_ptr<const CachedChunk> c) {
      std::lock_guard lock(mutex);
      (c ? chunks : skipped)++;
      changed.notify_all();
    };
  }
  void Wait(int total) {
    std::unique_lock lock(mutex);
    changed.wait_for(lock, std::chrono::seconds(5), [&] { return chunks + skipped >= total; });
  }
};

ChunkJob Job(int x, double priority, uint64_t connection, CancelFlag flag, ChunkCache::Done done) {
  return ChunkJob{{x, 0, 0}, priority, connection, std::move(flag), std::move(done)};
}

TEST(Scheduler, RunsTheNearestJobFirst) {
  GatedCache gate;
  Results results;
  Scheduler scheduler(&gate.cache, 1);
  scheduler.Submit(Job(0, 0, 1, Flag(), results.Callback()));
  gate.WaitHeld();
  for (int x : {5, 1, 3, 2, 4}) scheduler.Submit(Job(x, x * 10.0, 1, Flag(), results.Callback()));
  EXPECT_EQ(scheduler.queued(), 5u);
  gate.Release();
  EXPECT_EQ(gate.WaitOrder(6), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  results.Wait(6);
  EXPECT_EQ(results.chunks, 6);
}

TEST(Scheduler, ConnectionsTakeTurns) {
  GatedCache gate;
  Results results;
  Scheduler scheduler(&gate.cache, 1);
  scheduler.Submit(Job(0, 0, 9, Flag(), results.Callback()));
  gate.WaitHeld();
  // Connection 1 has three near jobs, connection 2 one far job: 2 still gets the second turn.
  for (int x : {1, 2, 3}) scheduler.Submit(Job(x, x, 1, Flag(), results.Callback()));
  scheduler.Submit(Job(100, 1e9, 2, Flag(), results.Callback()));
  gate.Release();
  EXPECT_EQ(gate.WaitOrder(5), (std::vector<int>{0, 1, 100, 2, 3}));
}

TEST(Scheduler, CancelledJobsAreSkippedWithoutGenerating) {
  GatedCache gate;
  Results results;
  Scheduler scheduler(&gate.cache, 1);
  scheduler.Submit(Job(0, 0, 1, Flag(), results.Callback()));
  gate.WaitHeld();
  const CancelFlag cancelled = Flag();
  scheduler.Submit(Job(7, 1, 1, cancelled, results.Callback()));
  scheduler.Submit(Job(8, 2, 1, cancelled, results.Callback()));
  // Another request (here: another connection) wants chunk 7 too: it is still generated.
  scheduler.Submit(Job(7, 3, 2, Flag(), results.Callback()));
  scheduler.Submit(Job(9, 4, 1, Flag(), results.Callback()));
  cancelled->store(true);
  gate.Release();
  results.Wait(5);
  EXPECT_EQ(results.skipped, 2);
  EXPECT_EQ(results.chunks, 3);
  // Connection 1's turn skips its two cancelled jobs and runs job 9; then connection 2's.
  EXPECT_EQ(gate.WaitOrder(3), (std::vector<int>{0, 9, 7}));
  EXPECT_EQ(gate.cache.counters().generated, 3u);
}

TEST(Scheduler, SweepDropsCancelledJobsAtOnce) {
  GatedCache gate;
  Results results;
  Scheduler scheduler(&gate.cache, 1);
  scheduler.Submit(Job(0, 0, 1, Flag(), results.Callback()));
  gate.WaitHeld();
  const CancelFlag cancelled = Flag();
  for (int x : {1, 2, 3}) scheduler.Submit(Job(x, x, 1, cancelled, results.Callback()));
  scheduler.Submit(Job(4, 4, 1, Flag(), results.Callback()));
  scheduler.Submit(Job(5, 5, 2, Flag(true), results.Callback()));  // another connection
  cancelled->store(true);
  scheduler.Sweep(1);
  {
    std::lock_guard lock(results.mutex);
    EXPECT_EQ(results.skipped, 3);  // while the worker is still held
  }
  EXPECT_EQ(scheduler.queued(), 2u);  // job 4, and connection 2's (not swept)
  gate.Release();
  results.Wait(6);
  EXPECT_EQ(gate.WaitOrder(2), (std::vector<int>{0, 4}));
}

TEST(Scheduler, StopAnswersQueuedJobsWithNothing) {
  GatedCache gate;
  Results results;
  Scheduler scheduler(&gate.cache, 1);
  scheduler.Submit(Job(0, 0, 1, Flag(), results.Callback()));
  gate.WaitHeld();
  for (int x : {1, 2}) scheduler.Submit(Job(x, x, 1, Flag(), results.Callback()));
  gate.Release();
  scheduler.Stop();
  results.Wait(3);
  EXPECT_EQ(results.chunks + results.skipped, 3);
  EXPECT_GE(results.chunks, 1);                                // the running one finished
  scheduler.Submit(Job(3, 3, 1, Flag(), results.Callback()));  // dropped, not run
  EXPECT_EQ(scheduler.queued(), 0u);
}

TEST(Scheduler, SeveralWorkersGenerateInParallel) {
  std::atomic<int> running{0}, peak{0};
  ChunkCache cache(0, [&](const CacheKey&) {
    const int now = ++running;
    int p = peak.load();
    while (now > p && !peak.compare_exchange_weak(p, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    --running;
    return CachedChunk{};
  });
  Results results;
  Scheduler scheduler(&cache, 2);
  for (int x = 0; x < 6; ++x) scheduler.Submit(Job(x, x, 1, Flag(), results.Callback()));
  results.Wait(6);
  EXPECT_EQ(results.chunks, 6);
  EXPECT_EQ(peak.load(), 2);
}

}  // namespace
}  // namespace cave
