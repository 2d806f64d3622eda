#include "common/protocol/region_chunks.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/common.hpp>

#include "common/chunk/region.h"

namespace cave::protocol {
namespace {

bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool Inside(const glm::dvec3& v, const glm::dvec3& lo, const glm::dvec3& hi) {
  return v.x >= lo.x && v.y >= lo.y && v.z >= lo.z && v.x <= hi.x && v.y <= hi.y && v.z <= hi.z;
}

RegionChunks Refuse(ErrorCode code, std::string message) {
  RegionChunks r;
  r.error = code;
  r.message = std::move(message);
  return r;
}

bool LevelOk(const ChunkKey& k) {
  return k.level >= 0 && k.level <= kMaxLevel;
}

std::string LevelText(const ChunkKey& k) {
  // Wire levels above kMaxLevel all read as kMaxLevel + 1 (messages.h).
  return k.level > kMaxLevel ? "above " + std::to_string(kMaxLevel) : std::to_string(k.level);
}

// The reach (region_chunks.h): the world's bounds grown by their largest extent.
struct Reach {
  glm::dvec3 lo{0.0}, hi{0.0};
  double grow = 0;
  std::string Text() const {
    return " the world's reach (its bounds grown by " + std::to_string(grow) + " m on every side)";
  }
};

Reach ReachOf(const WorldInfo& world) {
  const glm::dvec3 extent = world.bounds_max - world.bounds_min;
  Reach r;
  r.grow = std::max({extent.x, extent.y, extent.z});
  r.lo = world.bounds_min - r.grow;
  r.hi = world.bounds_max + r.grow;
  return r;
}

void SortChunksNearestFirst(std::vector<CoverChunk>* chunks, const glm::dvec3& focus,
                            double voxel_size, int chunk_size) {
  std::vector<std::pair<double, CoverChunk>> order;
  order.reserve(chunks->size());
  for (const CoverChunk& c : *chunks) {
    order.emplace_back(SquaredDistanceToChunkCentre(c.key, focus, voxel_size, chunk_size), c);
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second.key < b.second.key;
  });
  for (size_t i = 0; i < order.size(); ++i) (*chunks)[i] = order[i].second;
}

// The explicit form (request.keys non-empty): region_chunks.h's rule.
RegionChunks ChunksOfKeys(const RegionRequest& request, const WorldInfo& world, uint64_t max_chunks,
                          const Reach& reach) {
  if (request.kind != RegionRequest::Kind::kNone || request.lod) {
    return Refuse(ErrorCode::kBadRegion,
                  "explicit keys replace the region: give no box, sphere or lod with them");
  }
  if (request.keys.size() > max_chunks) {
    return Refuse(ErrorCode::kTooManyChunks,
                  "the request lists " + std::to_string(request.keys.size()) +
                      " keys; the limit is " + std::to_string(max_chunks));
  }
  const double side0 = world.voxel_size * world.chunk_size;
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const ChunkKey& k : request.keys) {
    if (!LevelOk(k)) {
      return Refuse(ErrorCode::kBadRegion, "key " + k.ToString() + " has level " + LevelText(k) +
                                               "; levels go up to " + std::to_string(kMaxLevel));
    }
    const double side = std::ldexp(side0, k.level);
    const glm::dvec3 k_lo = glm::dvec3(k.x, k.y, k.z) * side, k_hi = k_lo + side;
    if (!Inside(k_lo, reach.lo, reach.hi) || !Inside(k_hi, reach.lo, reach.hi)) {
      return Refuse(ErrorCode::kBadRegion, "key " + k.ToString() + " leaves" + reach.Text());
    }
    lo = glm::min(lo, k_lo);
    hi = glm::max(hi, k_hi);
  }
  Expected<std::vector<CoverChunk>> cover = CoverOfKeys(request.keys);
  if (!cover) return Refuse(ErrorCode::kBadRegion, "the keys are no cover: " + cover.error());
  RegionChunks out;
  out.chunks = *std::move(cover);
  out.focus = request.focus ? *request.focus : (lo + hi) * 0.5;
  SortChunksNearestFirst(&out.chunks, out.focus, world.voxel_size,
                         static_cast<int>(world.chunk_size));
  return out;
}

}  // namespace

std::vector<ChunkKey> RegionChunks::Keys() const {
  std::vector<ChunkKey> keys;
  keys.reserve(chunks.size());
  for (const CoverChunk& c : chunks) keys.push_back(c.key);
  return keys;
}

RegionChunks ChunksOfRequest(const RegionRequest& request, const WorldInfo& world,
                             uint64_t max_chunks) {
  assert(world.voxel_size > 0 && world.chunk_size > 0);
  const double vs = world.voxel_size;
  const int cs = static_cast<int>(world.chunk_size);
  const std::string over = "; the limit is " + std::to_string(max_chunks);
  if (request.held.size() > max_chunks) {
    return Refuse(ErrorCode::kTooManyChunks,
                  "the held list has " + std::to_string(request.held.size()) + " entries" + over);
  }
  for (const HeldChunk& h : request.held) {
    if (!LevelOk(h.key)) {
      return Refuse(ErrorCode::kBadRegion, "held chunk " + h.key.ToString() + " has level " +
                                               LevelText(h.key) + "; levels go up to " +
                                               std::to_string(kMaxLevel));
    }
    if (h.coarser_mask > kAllNeighbours) {
      return Refuse(ErrorCode::kBadRegion, "held chunk " + h.key.ToString() + " has coarser mask " +
                                               std::to_string(h.coarser_mask) +
                                               ", beyond the 26 neighbour bits");
    }
  }
  const bool lod = request.lod.has_value();
  if ((lod || !request.keys.empty()) && !world.lod_supported) {
    return Refuse(ErrorCode::kBadRegion,
                  "this world does not serve levels of detail (WorldInfo.lod_supported is "
                  "false): ask for a plain region, without lod or keys");
  }
  const Reach world_reach = ReachOf(world);
  if (!request.keys.empty()) {
    if (request.focus && !Finite(*request.focus)) {
      return Refuse(ErrorCode::kBadRegion, "the focus is not finite");
    }
    if (request.focus && !Inside(*request.focus, world_reach.lo, world_reach.hi)) {
      return Refuse(ErrorCode::kBadRegion, "the focus is outside" + world_reach.Text());
    }
    return ChunksOfKeys(request, world, max_chunks, world_reach);
  }
  const bool box = request.kind == RegionRequest::Kind::kBox;
  if (request.kind == RegionRequest::Kind::kNone) {
    return Refuse(ErrorCode::kBadRegion, "the request has neither a box nor a sphere");
  }
  if (box) {
    if (!Finite(request.box_min) || !Finite(request.box_max)) {
      return Refuse(ErrorCode::kBadRegion, "box corners not finite");
    }
    for (int a = 0; a < 3; ++a) {
      if (request.box_min[a] > request.box_max[a]) {
        return Refuse(ErrorCode::kBadRegion, "box min > max on an axis");
      }
    }
  } else {
    if (!Finite(request.centre)) return Refuse(ErrorCode::kBadRegion, "sphere centre not finite");
    if (!std::isfinite(request.radius) || !(request.radius >= 0)) {
      return Refuse(ErrorCode::kBadRegion, "sphere radius must be finite and >= 0");
    }
  }
  if (request.focus && !Finite(*request.focus)) {
    return Refuse(ErrorCode::kBadRegion, "the focus is not finite");
  }
  const glm::dvec3 reach_lo = world_reach.lo, reach_hi = world_reach.hi;
  const glm::dvec3 lo = box ? request.box_min : request.centre - request.radius;
  const glm::dvec3 hi = box ? request.box_max : request.centre + request.radius;
  const std::string reach = world_reach.Text();
  if (!Finite(lo) || !Finite(hi) || !Inside(lo, reach_lo, reach_hi) ||
      !Inside(hi, reach_lo, reach_hi)) {
    return Refuse(ErrorCode::kBadRegion,
                  std::string(box ? "the box" : "the sphere's bounding box") + " leaves" + reach);
  }
  if (request.focus && !Inside(*request.focus, reach_lo, reach_hi)) {
    return Refuse(ErrorCode::kBadRegion, "the focus is outside" + reach);
  }

  // Clip to the world, then bound the work before enumerating anything.
  const ChunkRange world_range = ChunkRangeOfBox(world.bounds_min, world.bounds_max, vs, cs);
  const ChunkRange range = Intersect(ChunkRangeOfBox(lo, hi, vs, cs), world_range);
  if (lod) {
    const LodPolicy policy{request.focus ? *request.focus : (lo + hi) * 0.5, *request.lod};
    if (Status checked = CheckLodPolicy(policy); !checked) {
      return Refuse(ErrorCode::kBadRegion, checked.error());
    }
    // The policy, sizes and range are valid now: what is left to fail is the count.
    Expected<std::vector<CoverChunk>> cover = LodCover(range, policy, vs, cs, max_chunks);
    if (!cover) return Refuse(ErrorCode::kTooManyChunks, cover.error());
    RegionChunks out;
    out.chunks = *std::move(cover);
    out.focus = policy.focus;
    return out;
  }
  const uint64_t count = range.Count();
  if (box && count > max_chunks) {
    return Refuse(ErrorCode::kTooManyChunks,
                  "the box meets " + std::to_string(count) + " chunks of the world" + over);
  }
  if (!box && count > kSphereBoxFactor * max_chunks) {
    return Refuse(
        ErrorCode::kTooManyChunks,
        "the sphere's bounding box meets " + std::to_string(count) + " chunks of the world" + over);
  }
  std::vector<ChunkKey> keys =
      box ? ChunksOfRange(range) : ChunksOfSphere(request.centre, request.radius, vs, cs, &range);
  if (keys.size() > max_chunks) {
    return Refuse(ErrorCode::kTooManyChunks, "the sphere meets " + std::to_string(keys.size()) +
                                                 " chunks of the world" + over);
  }
  RegionChunks out;
  out.focus = request.focus ? *request.focus : box ? (lo + hi) * 0.5 : request.centre;
  SortNearestFirst(&keys, out.focus, vs, cs);
  out.chunks.reserve(keys.size());
  for (const ChunkKey& k : keys) out.chunks.push_back({k, 0});
  return out;
}

}  // namespace cave::protocol
