// A shared cache of raw classification bricks (world_field.h): the raw material of a
// voxel (before cleanup) is a pure function of the voxel, so every chunk job of a
// process can take it from here instead of classifying its halo again.
//
// A brick is the 32^3 voxels [32 * key, 32 * key + 32) of the world lattice, whatever
// the chunk size: one bit per voxel, bit x of row y + 32 * z (4 KiB), or just a flag for
// a brick of one material (most bricks of a world are solid rock).
//
// The cache holds bricks up to a byte budget, evicting the least recently used. It is
// single-flight: when several threads want a brick nobody has, one computes it and the
// others wait for that result, so no brick is classified twice while it stays cached.
//
// Thread safety: every method may be called from any number of threads at once. Bricks
// are immutable once published; a returned shared_ptr keeps its brick alive after
// eviction.
#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>

#include <glm/vec3.hpp>

namespace cave {

struct RawBrick {
  static constexpr int kSize = 32;
  static constexpr int kRows = kSize * kSize;
  enum class Kind : uint8_t { kMixed, kAllStone, kAllAir };

  Kind kind = Kind::kMixed;
  // Bit x of rows[y + 32 * z] is voxel (x, y, z) of the brick, 1 for stone; only
  // meaningful for kMixed (uniform bricks keep none, to save memory).
  std::unique_ptr<std::array<uint32_t, kRows>> rows;

  uint32_t Row(int y, int z) const {
    return kind == Kind::kMixed ? (*rows)[y + kSize * z] : (kind == Kind::kAllStone ? ~0u : 0u);
  }
  // Sets kind to a uniform kind and drops the rows if every bit agrees.
  void Compact();
  size_t Bytes() const { return sizeof(RawBrick) + (rows ? sizeof(*rows) : 0); }
};

struct BrickCacheStats {
  uint64_t hits = 0, misses = 0, waits = 0, evictions = 0;
  size_t bricks = 0, bytes = 0;
};

class BrickCache {
 public:
  // A budget of 0 keeps nothing (every Get computes; still single-flight while computing).
  explicit BrickCache(size_t byte_budget) : budget_(byte_budget) {}

  using Compute = std::function<RawBrick(const glm::ivec3& key)>;
  // The brick at `key`, computed with `compute` (on this thread, without the lock held)
  // if no thread has it or is computing it. *computed says whether this call computed it.
  std::shared_ptr<const RawBrick> Get(const glm::ivec3& key, const Compute& compute,
                                      bool* computed) {
    return Get(key, compute, true, computed);
  }
  // As above, but if another thread is computing the brick, returns nullptr at once
  // instead of waiting (wait = false): a caller needing several bricks takes the free
  // ones first and waits for the busy ones last, so threads working on neighbouring
  // chunks share the bricks' work instead of queueing behind each other.
  std::shared_ptr<const RawBrick> Get(const glm::ivec3& key, const Compute& compute, bool wait,
                                      bool* computed);

  BrickCacheStats stats() const;
  size_t byte_budget() const { return budget_; }

 private:
  struct KeyHash {
    size_t operator()(const glm::ivec3& k) const {
      uint64_t h = static_cast<uint32_t>(k.x);
      h = h * 0x9e3779b97f4a7c15ull ^ static_cast<uint32_t>(k.y);
      h = h * 0x9e3779b97f4a7c15ull ^ static_cast<uint32_t>(k.z);
      return static_cast<size_t>(h * 0x9e3779b97f4a7c15ull >> 16);
    }
  };
  struct Entry {
    std::shared_ptr<const RawBrick> brick;  // null while being computed
    std::list<glm::ivec3>::iterator lru;    // valid once brick is set
  };
  void EvictLocked();

  const size_t budget_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::unordered_map<glm::ivec3, Entry, KeyHash> entries_;
  std::list<glm::ivec3> lru_;  // most recently used first; published entries only
  size_t bytes_ = 0;
  BrickCacheStats stats_;
};

}  // namespace cave
