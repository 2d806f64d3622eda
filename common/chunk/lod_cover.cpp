#include "common/chunk/lod_cover.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>

namespace cave {
namespace {

using Cell = glm::i64vec3;  // a cell position at some level, wide enough for key + d

constexpr int kNeighbourCount = 26;  // the bits of chunk_key.h's NeighbourBit

// The shortest text that reads back as v ("30", "0.5", "nan").
std::string Number(double v) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), v);
  return std::string(text, result.ptr);
}

std::string RangeText(const ChunkRange& r) {
  auto axis = [&](int a) { return std::to_string(r.lo[a]) + ".." + std::to_string(r.hi[a]); };
  return "[" + axis(0) + ", " + axis(1) + ", " + axis(2) + "]";
}

bool FitsInt32(int64_t v) {
  return v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max();
}

// The key of `cell` at `level`, or nothing if the cell lies outside int32 (then it is no
// chunk of any cover).
std::optional<ChunkKey> KeyOf(const Cell& cell, int level) {
  if (!FitsInt32(cell.x) || !FitsInt32(cell.y) || !FitsInt32(cell.z)) return std::nullopt;
  return ChunkKey(static_cast<int32_t>(cell.x), static_cast<int32_t>(cell.y),
                  static_cast<int32_t>(cell.z), level);
}

Cell CellOf(const ChunkKey& k) {
  return Cell(k.x, k.y, k.z);
}

// The level-`to` cell that contains level-`from` cell c (to >= from); >> on int64 floors.
Cell Ancestor(const Cell& c, int from, int to) {
  const int s = to - from;
  return Cell(c.x >> s, c.y >> s, c.z >> s);
}

// Chunk keys hashed for the look-ups below (only looked up and iterated into a queue or
// a list that is sorted afterwards, so the table's order cannot reach the result).
struct KeyHash {
  size_t operator()(const ChunkKey& k) const noexcept {
    uint64_t h = static_cast<uint32_t>(k.x) * 0x9E3779B97F4A7C15ull +
                 static_cast<uint32_t>(k.y) * 0xC2B2AE3D27D4EB4Full +
                 static_cast<uint32_t>(k.z) * 0x165667B19E3779F9ull +
                 static_cast<uint32_t>(k.level);
    h ^= h >> 31;  // splitmix64's finaliser
    h *= 0xBF58476D1CE4E5B9ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};
using KeySet = std::unordered_set<ChunkKey, KeyHash>;

// The chunk of `cover` at a level in [lowest, highest] (lowest > key.level) whose closed
// box meets the closed box of `key` without containing it, if any: at level lv those are
// the level-lv cells over key's 3x3x3 neighbourhood, at most 2 per axis.
std::optional<ChunkKey> TouchingChunk(const KeySet& cover, const ChunkKey& key, int lowest,
                                      int highest) {
  const Cell c = CellOf(key);
  for (int lv = lowest; lv <= highest; ++lv) {
    const Cell lo = Ancestor(c - Cell(1), key.level, lv);
    const Cell hi = Ancestor(c + Cell(1), key.level, lv);
    const Cell own = Ancestor(c, key.level, lv);
    for (int64_t x = lo.x; x <= hi.x; ++x)
      for (int64_t y = lo.y; y <= hi.y; ++y)
        for (int64_t z = lo.z; z <= hi.z; ++z) {
          if (Cell(x, y, z) == own) continue;  // contains key: an overlap, not a neighbour
          const std::optional<ChunkKey> k = KeyOf(Cell(x, y, z), lv);
          if (k && cover.count(*k)) return k;
        }
  }
  return std::nullopt;
}

// The chunk of `cover` at a level in [lowest, highest] that contains `key`, if any.
std::optional<ChunkKey> ContainingChunk(const KeySet& cover, const ChunkKey& key, int lowest,
                                        int highest) {
  for (int lv = lowest; lv <= highest; ++lv) {
    const std::optional<ChunkKey> k = KeyOf(Ancestor(CellOf(key), key.level, lv), lv);
    if (k && cover.count(*k)) return k;
  }
  return std::nullopt;
}

// Rule 3 of the header. The parents of the 26 neighbour cells are at most 8 cells: look
// those up once, then give each direction the bit of its cell's parent.
uint32_t CoarserMask(const KeySet& cover, const ChunkKey& key) {
  if (key.level >= kMaxLevel) return 0;
  const int up = key.level + 1;
  const Cell c = CellOf(key);
  const Cell lo = Ancestor(c - Cell(1), key.level, up), hi = Ancestor(c + Cell(1), key.level, up);
  bool coarse[2][2][2] = {};
  bool any = false;
  for (int64_t x = lo.x; x <= hi.x; ++x)
    for (int64_t y = lo.y; y <= hi.y; ++y)
      for (int64_t z = lo.z; z <= hi.z; ++z) {
        const std::optional<ChunkKey> k = KeyOf(Cell(x, y, z), up);
        if (k && cover.count(*k)) any = coarse[x - lo.x][y - lo.y][z - lo.z] = true;
      }
  if (!any) return 0;
  uint32_t mask = 0;
  for (int bit = 0; bit < kNeighbourCount; ++bit) {
    const Cell p = Ancestor(c + Cell(NeighbourDirection(bit)), key.level, up) - lo;
    if (coarse[p.x][p.y][p.z]) mask |= 1u << bit;
  }
  return mask;
}

// Side in metres of a level-l chunk; exact (a power-of-two scaling).
double Side(int level, double voxel_size, int chunk_size) {
  return std::ldexp(voxel_size * chunk_size, level);
}

// Distance in metres from `p` to the nearest point of the chunk's closed AABB.
double DistanceToAabb(const ChunkKey& k, const glm::dvec3& p, double voxel_size, int chunk_size) {
  const double side = Side(k.level, voxel_size, chunk_size);
  const Cell c = CellOf(k);
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = static_cast<double>(c[a]) * side, hi = lo + side;
    const double d = p[a] < lo ? lo - p[a] : p[a] > hi ? p[a] - hi : 0.0;
    d2 += d * d;
  }
  return std::sqrt(d2);
}

// Squared distance from `p` to the chunk's centre; for level 0 the same sum as
// SquaredDistanceToChunkCentre (region.h), so level-0 covers stream in the same order.
double SquaredDistanceToCentre(const ChunkKey& k, const glm::dvec3& p, double voxel_size,
                               int chunk_size) {
  const double side = Side(k.level, voxel_size, chunk_size);
  const glm::dvec3 centre = (glm::dvec3(k.x, k.y, k.z) + 0.5) * side;
  const glm::dvec3 d = centre - p;
  return d.x * d.x + d.y * d.y + d.z * d.z;
}

// The level-0 chunks [lo, hi] (inclusive) that a level-l cell covers.
std::pair<Cell, Cell> Level0Span(const Cell& c, int level) {
  const int64_t n = int64_t{1} << level;
  return {c * n, c * n + (n - 1)};
}

bool Meets(const Cell& c, int level, const ChunkRange& r) {
  const auto [lo, hi] = Level0Span(c, level);
  for (int a = 0; a < 3; ++a) {
    if (hi[a] < r.lo[a] || lo[a] > r.hi[a]) return false;
  }
  return true;
}

bool Inside(const Cell& c, int level, const ChunkRange& r) {
  const auto [lo, hi] = Level0Span(c, level);
  for (int a = 0; a < 3; ++a) {
    if (lo[a] < r.lo[a] || hi[a] > r.hi[a]) return false;
  }
  return true;
}

// Replaces *cover's chunk `k` (level >= 1) by its 8 children and queues them.
void Split(const ChunkKey& k, KeySet* cover, std::vector<ChunkKey>* work) {
  assert(k.level >= 1);
  cover->erase(k);
  for (int i = 0; i < 8; ++i) {
    const ChunkKey child(2 * k.x + (i & 1), 2 * k.y + ((i >> 1) & 1), 2 * k.z + (i >> 2),
                         k.level - 1);
    cover->insert(child);
    work->push_back(child);
  }
}

}  // namespace

Status CheckLodPolicy(const LodPolicy& policy) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(policy.focus[a])) {
      return Unexpected("the LOD focus must be finite, got " + Number(policy.focus[a]) +
                        " on axis " + std::to_string(a));
    }
  }
  const std::vector<double>& s = policy.level_start;
  if (s.size() > static_cast<size_t>(kMaxLevel)) {
    return Unexpected("the LOD policy gives " + std::to_string(s.size()) +
                      " level starts; levels go up to " + std::to_string(kMaxLevel));
  }
  for (size_t i = 0; i < s.size(); ++i) {
    const std::string name = "level_start[" + std::to_string(i) + "]";
    if (!std::isfinite(s[i]) || s[i] <= 0) {
      return Unexpected(name + " must be finite and > 0 (metres), got " + Number(s[i]));
    }
    if (i > 0 && !(s[i] > s[i - 1])) {
      return Unexpected(name + " = " + Number(s[i]) + " must be greater than level_start[" +
                        std::to_string(i - 1) + "] = " + Number(s[i - 1]) +
                        ": the starts increase strictly");
    }
  }
  return OkStatus();
}

Expected<std::vector<CoverChunk>> LodCover(const ChunkRange& region, const LodPolicy& policy,
                                           double voxel_size, int chunk_size, uint64_t max_chunks) {
  if (Status s = CheckLodPolicy(policy); !s) return Unexpected(s.error());
  if (!std::isfinite(voxel_size) || voxel_size <= 0) {
    return Unexpected("the voxel size must be finite and > 0, got " + Number(voxel_size));
  }
  if (chunk_size <= 0) {
    return Unexpected("the chunk size must be > 0, got " + std::to_string(chunk_size));
  }
  if (region.Count() == 0) return std::vector<CoverChunk>();
  for (int a = 0; a < 3; ++a) {
    if (!FitsInt32(region.lo[a]) || !FitsInt32(region.hi[a])) {
      return Unexpected("the chunk range " + RangeText(region) + " does not lie within int32");
    }
  }
  auto too_many = [&] {
    return Unexpected("the LOD cover of the chunk range " + RangeText(region) + " has more than " +
                      std::to_string(max_chunks) + " chunks");
  };

  // Step 1, top-down. Every top cell meeting the range holds at least one cover chunk, so
  // their count is checked before any is built.
  const int top = static_cast<int>(policy.level_start.size());
  const ChunkRange top_range{Ancestor(region.lo, 0, top), Ancestor(region.hi, 0, top)};
  if (top_range.Count() > max_chunks) return too_many();
  KeySet cover;
  std::vector<ChunkKey> stack;
  for (int64_t x = top_range.lo.x; x <= top_range.hi.x; ++x)
    for (int64_t y = top_range.lo.y; y <= top_range.hi.y; ++y)
      for (int64_t z = top_range.lo.z; z <= top_range.hi.z; ++z) {
        stack.push_back(*KeyOf(Cell(x, y, z), top));
        while (!stack.empty()) {
          const ChunkKey c = stack.back();
          stack.pop_back();
          if (c.level == 0 || (Inside(CellOf(c), c.level, region) &&
                               DistanceToAabb(c, policy.focus, voxel_size, chunk_size) >=
                                   policy.level_start[c.level - 1])) {
            cover.insert(c);
            if (cover.size() > max_chunks) return too_many();
            continue;
          }
          for (int i = 0; i < 8; ++i) {
            const Cell child(2 * int64_t{c.x} + (i & 1), 2 * int64_t{c.y} + ((i >> 1) & 1),
                             2 * int64_t{c.z} + (i >> 2));
            if (Meets(child, c.level - 1, region)) stack.push_back(*KeyOf(child, c.level - 1));
          }
        }
      }

  // Step 2, balance. Each chunk f is checked once as the finer side: while the cell next
  // to it in some direction lies in a chunk two or more levels coarser, that chunk splits
  // (its children lie inside the range, as it did, and are queued in turn). Splits only
  // refine, so a chunk once checked stays balanced against its neighbours; every
  // imbalance has a finer side whose same-level neighbour cell lies in the coarser chunk.
  std::vector<ChunkKey> work(cover.begin(), cover.end());
  while (!work.empty()) {
    const ChunkKey f = work.back();
    work.pop_back();
    if (f.level + 2 > top || !cover.count(f)) continue;
    while (const std::optional<ChunkKey> coarse = TouchingChunk(cover, f, f.level + 2, top)) {
      Split(*coarse, &cover, &work);
      if (cover.size() > max_chunks) return too_many();
    }
  }

  // Steps 3 and 4.
  std::vector<std::pair<double, CoverChunk>> order;
  order.reserve(cover.size());
  for (const ChunkKey& k : cover) {
    order.push_back({SquaredDistanceToCentre(k, policy.focus, voxel_size, chunk_size),
                     CoverChunk{k, CoarserMask(cover, k)}});
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return a.second.key < b.second.key;
  });
  std::vector<CoverChunk> result;
  result.reserve(order.size());
  for (auto& [d2, chunk] : order) result.push_back(chunk);
  return result;
}

Expected<std::vector<CoverChunk>> CoverOfKeys(const std::vector<ChunkKey>& keys) {
  KeySet cover;
  cover.reserve(keys.size());
  int top = 0;  // no look-up above the coarsest level present
  for (const ChunkKey& k : keys) {
    if (k.level < 0 || k.level > kMaxLevel) {
      return Unexpected("chunk " + k.ToString() + " has level " + std::to_string(k.level) +
                        ", outside 0.." + std::to_string(kMaxLevel));
    }
    if (!cover.insert(k).second) return Unexpected("chunk " + k.ToString() + " appears twice");
    top = std::max(top, k.level);
  }
  for (const ChunkKey& k : keys) {
    if (const std::optional<ChunkKey> outer = ContainingChunk(cover, k, k.level + 1, top)) {
      return Unexpected("chunks " + k.ToString() + " and " + outer->ToString() +
                        " overlap (the second contains the first)");
    }
  }
  // Every imbalance is seen from its finer side.
  for (const ChunkKey& k : keys) {
    if (const std::optional<ChunkKey> coarse = TouchingChunk(cover, k, k.level + 2, top)) {
      return Unexpected("chunks " + k.ToString() + " and " + coarse->ToString() +
                        " touch but are " + std::to_string(coarse->level - k.level) +
                        " levels apart (at most 1 is allowed)");
    }
  }
  std::vector<CoverChunk> result;
  result.reserve(keys.size());
  for (const ChunkKey& k : keys) result.push_back({k, CoarserMask(cover, k)});
  return result;
}

}  // namespace cave
