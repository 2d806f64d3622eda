#include "common/chunk/region.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace cave {
namespace {

// Used by assertions only.
[[maybe_unused]] bool InInt32(const ChunkRange& r) {
  constexpr int64_t kMin = std::numeric_limits<int32_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int32_t>::max();
  for (int a = 0; a < 3; ++a) {
    if (r.lo[a] < kMin || r.hi[a] > kMax) return false;
  }
  return true;
}

// floor(v / voxel_size / chunk_size) as the offline tool always computed it (two
// divisions, not one by the product, so that every caller rounds alike), clamped to
// +-2^62 so that absurd but finite inputs cannot overflow the conversion.
int64_t ChunkCoordinate(double v, double voxel_size, int chunk_size) {
  const double c = std::floor(v / voxel_size / chunk_size);
  constexpr double kLimit = 4.611686018427387904e18;  // 2^62
  return static_cast<int64_t>(std::clamp(c, -kLimit, kLimit));
}

}  // namespace

uint64_t ChunkRange::Count() const {
  uint64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (hi[a] < lo[a]) return 0;
    // hi - lo can reach 2^63, past int64: subtract as unsigned (exact, since hi >= lo).
    const uint64_t n = static_cast<uint64_t>(hi[a]) - static_cast<uint64_t>(lo[a]) + 1;
    if (count > std::numeric_limits<uint64_t>::max() / n) {
      return std::numeric_limits<uint64_t>::max();
    }
    count *= n;
  }
  return count;
}

ChunkRange ChunkRangeOfBox(const glm::dvec3& min, const glm::dvec3& max, double voxel_size,
                           int chunk_size) {
  assert(voxel_size > 0 && chunk_size > 0);
  ChunkRange r;
  for (int a = 0; a < 3; ++a) {
    assert(std::isfinite(min[a]) && std::isfinite(max[a]));
    r.lo[a] = ChunkCoordinate(min[a], voxel_size, chunk_size);
    r.hi[a] = ChunkCoordinate(max[a], voxel_size, chunk_size);
  }
  return r;
}

ChunkRange Intersect(const ChunkRange& a, const ChunkRange& b) {
  ChunkRange r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = std::max(a.lo[i], b.lo[i]);
    r.hi[i] = std::min(a.hi[i], b.hi[i]);
  }
  return r;
}

std::vector<ChunkKey> ChunksOfBox(const glm::dvec3& min, const glm::dvec3& max, double voxel_size,
                                  int chunk_size) {
  return ChunksOfRange(ChunkRangeOfBox(min, max, voxel_size, chunk_size));
}

std::vector<ChunkKey> ChunksOfRange(const ChunkRange& r) {
  assert(InInt32(r));
  std::vector<ChunkKey> keys;
  keys.reserve(r.Count());
  for (int64_t x = r.lo.x; x <= r.hi.x; ++x)
    for (int64_t y = r.lo.y; y <= r.hi.y; ++y)
      for (int64_t z = r.lo.z; z <= r.hi.z; ++z)
        keys.push_back({static_cast<int32_t>(x), static_cast<int32_t>(y), static_cast<int32_t>(z)});
  return keys;
}

std::vector<ChunkKey> ChunksOfSphere(const glm::dvec3& centre, double radius, double voxel_size,
                                     int chunk_size, const ChunkRange* clip) {
  assert(std::isfinite(radius) && radius >= 0);
  ChunkRange r = ChunkRangeOfBox(centre - radius, centre + radius, voxel_size, chunk_size);
  if (clip) r = Intersect(r, *clip);
  assert(InInt32(r));
  const double side = voxel_size * chunk_size;
  const double r2 = radius * radius;
  std::vector<ChunkKey> keys;
  for (int64_t x = r.lo.x; x <= r.hi.x; ++x)
    for (int64_t y = r.lo.y; y <= r.hi.y; ++y)
      for (int64_t z = r.lo.z; z <= r.hi.z; ++z) {
        const glm::i64vec3 k(x, y, z);
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double lo = static_cast<double>(k[a]) * side, hi = lo + side;
          const double d = centre[a] < lo ? lo - centre[a] : centre[a] > hi ? centre[a] - hi : 0.0;
          d2 += d * d;
        }
        if (d2 <= r2) {
          keys.push_back(
              {static_cast<int32_t>(x), static_cast<int32_t>(y), static_cast<int32_t>(z)});
        }
      }
  return keys;
}

double SquaredDistanceToChunkCentre(const ChunkKey& key, const glm::dvec3& point, double voxel_size,
                                    int chunk_size) {
  // ldexp is exact, and the identity at level 0 (so level-0 orders are unchanged).
  const double side = std::ldexp(voxel_size * chunk_size, key.level);
  const glm::dvec3 centre = (glm::dvec3(key.x, key.y, key.z) + 0.5) * side;
  const glm::dvec3 d = centre - point;
  return d.x * d.x + d.y * d.y + d.z * d.z;
}

void SortNearestFirst(std::vector<ChunkKey>* keys, const glm::dvec3& focus, double voxel_size,
                      int chunk_size) {
  std::vector<std::pair<double, ChunkKey>> order;
  order.reserve(keys->size());
  for (const ChunkKey& k : *keys) {
    order.emplace_back(SquaredDistanceToChunkCentre(k, focus, voxel_size, chunk_size), k);
  }
  std::sort(order.begin(), order.end());
  for (size_t i = 0; i < order.size(); ++i) (*keys)[i] = order[i].second;
}

}  // namespace cave
