// The shared cache of encoded chunks: least recently used entries are evicted to keep
// the bytes under a budget, and generation is single-flight: while one thread
// generates a chunk, every other Get of that key joins it instead of generating again
// (two clients asking for one chunk cause one generation).
//
// Chunks are immutable and handed out as shared_ptr<const CachedChunk>: eviction never
// invalidates a chunk that a session is still sending.
//
// Thread safety: every method may be called from any thread. Callbacks run without the
// cache's lock held, so they may call Get again.
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/chunk/chunk_key.h"

namespace cave {

struct CachedChunk {
  uint64_t hash = 0;   // HashBytes(bytes)
  bool empty = false;  // no triangles
  std::string bytes;   // the canonical encoding (common/chunk/chunk_encoding.h)
};

struct CacheCounters {
  uint64_t generated = 0;  // generator calls
  uint64_t hits = 0;       // Gets answered from the cache
  uint64_t joins = 0;      // Gets that joined a generation already running
  uint64_t evictions = 0;  // entries dropped for the budget
  uint64_t bytes = 0;      // bytes held now (entries' payloads plus overhead)
  uint64_t entries = 0;    // entries held now
};

class ChunkCache {
 public:
  // Must be pure and thread-safe (GenerateChunk + EncodeChunk is); runs on the thread
  // that called Get.
  using Generator = std::function<CachedChunk(const ChunkKey&)>;
  using Done = std::function<void(std::shared_ptr<const CachedChunk>)>;

  // What one entry costs beyond its bytes: the map and list nodes and the shared_ptr's
  // control block, rounded up; it makes the budget count empty chunks too.
  static constexpr uint64_t kEntryOverhead = 256;

  // budget_bytes == 0 caches nothing (single-flight still applies).
  ChunkCache(uint64_t budget_bytes, Generator generator);

  // Delivers the chunk of `key` to `done`, exactly once: at once from the cache (a hit),
  // or after the generation another thread is running (a join; `done` then runs on that
  // thread), or by generating it on this thread (then the joiners' callbacks run here
  // too, after `done`). A chunk larger than the whole budget is delivered but not kept.
  void Get(const ChunkKey& key, Done done);

  CacheCounters counters() const;

 private:
  struct Entry {
    std::shared_ptr<const CachedChunk> chunk;
    std::list<ChunkKey>::iterator lru;  // position in lru_
  };
  void InsertLocked(const ChunkKey& key, std::shared_ptr<const CachedChunk> chunk);

  const uint64_t budget_;
  const Generator generator_;
  mutable std::mutex mutex_;
  std::map<ChunkKey, Entry> entries_;
  std::list<ChunkKey> lru_;                          // most recently used first
  std::map<ChunkKey, std::vector<Done>> in_flight_;  // generating now: the joiners
  CacheCounters counters_;
};

}  // namespace cave
