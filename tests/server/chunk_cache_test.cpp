#include "server/chunk_cache.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cave {
namespace {

// A chunk of `size` bytes named after its key.
CachedChunk FakeChunk(const ChunkKey& key, size_t size) {
  CachedChunk c;
  c.hash = static_cast<uint64_t>(key.x) * 1000 + 7;
  c.bytes.assign(size, static_cast<char>('a' + (key.x & 15)));
  return c;
}

std::shared_ptr<const CachedChunk> GetNow(ChunkCache& cache, const ChunkKey& key,
                                          MeshEncoding encoding = MeshEncoding::kRaw) {
  std::shared_ptr<const CachedChunk> out;
  cache.Get({key, encoding}, [&](std::shared_ptr<const CachedChunk> c) { out = std::move(c); });
  return out;
}

TEST(ChunkCache, SecondGetIsAHit) {
  std::atomic<int> calls{0};
  ChunkCache cache(1 << 20, [&](const CacheKey& key) {
    const ChunkKey& k = key.chunk;
    ++calls;
    return FakeChunk(k, 100);
  });
  const auto a = GetNow(cache, {1, 2, 3});
  const auto b = GetNow(cache, {1, 2, 3});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a, b);  // the same immutable entry
  EXPECT_EQ(calls.load(), 1);
  const CacheCounters c = cache.counters();
  EXPECT_EQ(c.generated, 1u);
  EXPECT_EQ(c.hits, 1u);
  EXPECT_EQ(c.entries, 1u);
  EXPECT_EQ(c.bytes, 100 + ChunkCache::kEntryOverhead);
}

TEST(ChunkCache, ConcurrentGetsOfOneKeyGenerateOnce) {
  constexpr int kThreads = 8;
  std::atomic<int> calls{0};
  ChunkCache* self = nullptr;
  ChunkCache cache(1 << 20, [&](const CacheKey& key) {
    const ChunkKey& k = key.chunk;
    ++calls;
    // Hold the generation until every other thread has joined it (bounded wait).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (self->counters().joins < kThreads - 1 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return FakeChunk(k, 10);
  });
  self = &cache;
  std::vector<std::shared_ptr<const CachedChunk>> got(kThreads);
  std::atomic<int> delivered{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      cache.Get({{4, 4, 4}}, [&, t](std::shared_ptr<const CachedChunk> c) {
        got[t] = std::move(c);
        ++delivered;
      });
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(delivered.load(), kThreads);
  EXPECT_EQ(calls.load(), 1);
  const CacheCounters c = cache.counters();
  EXPECT_EQ(c.generated, 1u);
  EXPECT_EQ(c.joins, static_cast<uint64_t>(kThreads - 1));
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
}

TEST(ChunkCache, DistinctKeysGenerateSeparately) {
  std::atomic<int> calls{0};
  ChunkCache cache(1 << 20, [&](const CacheKey& key) {
    const ChunkKey& k = key.chunk;
    ++calls;
    return FakeChunk(k, 10);
  });
  GetNow(cache, {1, 0, 0});
  GetNow(cache, {2, 0, 0});
  EXPECT_EQ(calls.load(), 2);
  EXPECT_EQ(cache.counters().joins, 0u);
}

TEST(ChunkCache, LeastRecentlyUsedIsEvictedToKeepTheBudget) {
  constexpr uint64_t kEntry = 1000 + ChunkCache::kEntryOverhead;
  std::vector<ChunkKey> generated;
  ChunkCache cache(3 * kEntry, [&](const CacheKey& key) {
    const ChunkKey& k = key.chunk;
    generated.push_back(k);
    return FakeChunk(k, 1000);
  });
  GetNow(cache, {1, 0, 0});
  GetNow(cache, {2, 0, 0});
  GetNow(cache, {3, 0, 0});
  GetNow(cache, {1, 0, 0});  // 1 becomes the most recent: 2 is now the oldest
  GetNow(cache, {4, 0, 0});  // over budget: 2 goes
  CacheCounters c = cache.counters();
  EXPECT_EQ(c.evictions, 1u);
  EXPECT_EQ(c.entries, 3u);
  EXPECT_LE(c.bytes, 3 * kEntry);
  generated.clear();
  GetNow(cache, {1, 0, 0});
  GetNow(cache, {3, 0, 0});
  GetNow(cache, {4, 0, 0});
  EXPECT_TRUE(generated.empty());  // all still cached
  GetNow(cache, {2, 0, 0});
  ASSERT_EQ(generated.size(), 1u);  // 2 was evicted and is generated again
  EXPECT_EQ(generated[0], (ChunkKey{2, 0, 0}));
}

TEST(ChunkCache, ChunkLargerThanTheBudgetIsDeliveredButNotKept) {
  int calls = 0;
  ChunkCache cache(500, [&](const CacheKey& key) {
    const ChunkKey& k = key.chunk;
    ++calls;
    return FakeChunk(k, 1000);
  });
  const auto a = GetNow(cache, {1, 0, 0});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->bytes.size(), 1000u);
  EXPECT_EQ(cache.counters().entries, 0u);
  GetNow(cache, {1, 0, 0});
  EXPECT_EQ(calls, 2);
}

TEST(ChunkCache, EvictedChunksStayValidForTheirHolders) {
  ChunkCache cache(0, [](const CacheKey& k) { return FakeChunk(k.chunk, 50); });
  const auto a = GetNow(cache, {9, 0, 0});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->bytes, std::string(50, 'a' + 9));
}

TEST(ChunkCache, EachEncodingIsItsOwnEntryAndPeekNeverGenerates) {
  std::vector<CacheKey> made;
  ChunkCache cache(1 << 20, [&](const CacheKey& key) {
    made.push_back(key);
    CachedChunk c = FakeChunk(key.chunk, key.encoding == MeshEncoding::kRaw ? 400 : 100);
    c.encoding = key.encoding;
    return c;
  });
  EXPECT_EQ(cache.Peek({{1, 0, 0}, MeshEncoding::kRaw}), nullptr);
  const auto raw = GetNow(cache, {1, 0, 0}, MeshEncoding::kRaw);
  const auto packed = GetNow(cache, {1, 0, 0}, MeshEncoding::kMeshopt);
  ASSERT_TRUE(raw && packed);
  EXPECT_NE(raw, packed);
  EXPECT_EQ(packed->encoding, MeshEncoding::kMeshopt);
  EXPECT_EQ(made.size(), 2u);
  EXPECT_EQ(cache.Peek({{1, 0, 0}, MeshEncoding::kMeshopt}), packed);
  EXPECT_EQ(made.size(), 2u);
  // The budget counts both encodings' bytes.
  EXPECT_EQ(cache.counters().bytes, 500 + 2 * ChunkCache::kEntryOverhead);
}

}  // namespace
}  // namespace cave
