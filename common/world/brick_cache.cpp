#include "common/world/brick_cache.h"

#include <algorithm>

namespace cave {

void RawBrick::Compact() {
  if (kind != Kind::kMixed || rows == nullptr) return;
  const bool all_stone =
      std::all_of(rows->begin(), rows->end(), [](uint32_t r) { return r == ~0u; });
  const bool all_air = std::all_of(rows->begin(), rows->end(), [](uint32_t r) { return r == 0u; });
  if (all_stone || all_air) {
    kind = all_stone ? Kind::kAllStone : Kind::kAllAir;
    rows.reset();
  }
}

std::shared_ptr<const RawBrick> BrickCache::Get(const glm::ivec3& key, const Compute& compute,
                                                bool wait, bool* computed) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    auto it = entries_.find(key);
    if (it == entries_.end()) break;  // nobody has it: compute below
    if (it->second.brick != nullptr) {
      ++stats_.hits;
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      *computed = false;
      return it->second.brick;
    }
    // Another thread is computing it: wait, then look again (with a zero budget the
    // result may already be gone, and then we compute it ourselves).
    if (!wait) {
      *computed = false;
      return nullptr;
    }
    ++stats_.waits;
    ready_.wait(lock);
  }
  ++stats_.misses;
  entries_.emplace(key, Entry{});  // the single-flight marker
  lock.unlock();
  auto brick = std::make_shared<const RawBrick>(compute(key));
  lock.lock();
  Entry& e = entries_.at(key);
  e.brick = brick;
  lru_.push_front(key);
  e.lru = lru_.begin();
  bytes_ += brick->Bytes();
  EvictLocked();
  lock.unlock();
  ready_.notify_all();
  *computed = true;
  return brick;
}

void BrickCache::EvictLocked() {
  while (bytes_ > budget_ && !lru_.empty()) {
    auto it = entries_.find(lru_.back());
    bytes_ -= it->second.brick->Bytes();
    entries_.erase(it);
    lru_.pop_back();
    ++stats_.evictions;
  }
}

BrickCacheStats BrickCache::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  BrickCacheStats s = stats_;
  s.bricks = lru_.size();
  s.bytes = bytes_;
  return s;
}

}  // namespace cave
