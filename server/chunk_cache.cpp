#include "server/chunk_cache.h"

#include <cassert>
#include <utility>

namespace cave {

ChunkCache::ChunkCache(uint64_t budget_bytes, Generator generator)
    : budget_(budget_bytes), generator_(std::move(generator)) {}

void ChunkCache::Get(const CacheKey& key, Done done) {
  {
    std::unique_lock lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      ++counters_.hits;
      std::shared_ptr<const CachedChunk> chunk = it->second.chunk;
      lock.unlock();
      done(std::move(chunk));
      return;
    }
    if (auto it = in_flight_.find(key); it != in_flight_.end()) {
      it->second.push_back(std::move(done));
      ++counters_.joins;
      return;
    }
    in_flight_.emplace(key, std::vector<Done>{});
    ++counters_.generated;
  }
  auto chunk = std::make_shared<const CachedChunk>(generator_(key));
  std::vector<Done> joiners;
  {
    std::lock_guard lock(mutex_);
    auto it = in_flight_.find(key);
    joiners = std::move(it->second);
    in_flight_.erase(it);
    InsertLocked(key, chunk);
  }
  done(chunk);
  for (Done& d : joiners) d(chunk);
}

void ChunkCache::InsertLocked(const CacheKey& key, std::shared_ptr<const CachedChunk> chunk) {
  const uint64_t cost = chunk->bytes.size() + kEntryOverhead;
  if (cost > budget_) return;
  assert(entries_.count(key) == 0);  // only the one generating thread inserts a key
  lru_.push_front(key);
  entries_.emplace(key, Entry{std::move(chunk), lru_.begin()});
  counters_.bytes += cost;
  ++counters_.entries;
  while (counters_.bytes > budget_) {
    auto victim = entries_.find(lru_.back());
    counters_.bytes -= victim->second.chunk->bytes.size() + kEntryOverhead;
    --counters_.entries;
    ++counters_.evictions;
    entries_.erase(victim);
    lru_.pop_back();
  }
}

std::shared_ptr<const CachedChunk> ChunkCache::Peek(const CacheKey& key) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  ++counters_.hits;
  return it->second.chunk;
}

CacheCounters ChunkCache::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace cave
