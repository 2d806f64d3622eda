// The shared cache of chunks' wire bytes, one entry per chunk and mesh encoding
// (common/chunk/chunk_codec.h): least recently used entries are evicted to keep the
// bytes under a budget, and generation is single-flight: while one thread makes an
// entry, every other Get of that key and encoding joins it instead of making it again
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

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_key.h"

namespace cave {

struct CachedChunk {
  uint64_t hash = 0;       // HashBytes of the canonical encoding
  bool empty = false;      // no triangles
  uint64_t triangles = 0;  // for bytes-per-triangle statistics
  MeshEncoding encoding = MeshEncoding::kRaw;
  std::string bytes;  // the chunk in `encoding`, sent as they are
};

// What one Get asks for: a chunk's bytes are a function of its key (level included) and
// its coarser mask (coarse_band.h), so both are part of the key.
struct CacheKey {
  ChunkKey chunk;
  MeshEncoding encoding = MeshEncoding::kRaw;
  uint32_t coarser_mask = 0;  // chunk_key.h's neighbour bits
  friend auto operator<=>(const CacheKey&, const CacheKey&) = default;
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
  // Makes the entry of a key: pure and thread-safe (GenerateChunk + EncodeMesh is), with
  // its result's encoding the key's; runs on the thread that called Get, without the
  // cache's lock (so it may Peek).
  using Generator = std::function<CachedChunk(const CacheKey&)>;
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
  void Get(const CacheKey& key, Done done);

  // The entry of `key` if it is cached now (counted as a hit), else null; never waits
  // or generates. Lets a generator make one encoding from another instead of
  // generating the chunk again.
  std::shared_ptr<const CachedChunk> Peek(const CacheKey& key);

  CacheCounters counters() const;

 private:
  struct Entry {
    std::shared_ptr<const CachedChunk> chunk;
    std::list<CacheKey>::iterator lru;  // position in lru_
  };
  void InsertLocked(const CacheKey& key, std::shared_ptr<const CachedChunk> chunk);

  const uint64_t budget_;
  const Generator generator_;
  mutable std::mutex mutex_;
  std::map<CacheKey, Entry> entries_;
  std::list<CacheKey> lru_;                          // most recently used first
  std::map<CacheKey, std::vector<Done>> in_flight_;  // generating now: the joiners
  CacheCounters counters_;
};

}  // namespace cave
