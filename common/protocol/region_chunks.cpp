#include "common/protocol/region_chunks.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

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

}  // namespace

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
  const glm::dvec3 extent = world.bounds_max - world.bounds_min;
  const double grow = std::max({extent.x, extent.y, extent.z});
  const glm::dvec3 reach_lo = world.bounds_min - grow, reach_hi = world.bounds_max + grow;
  const glm::dvec3 lo = box ? request.box_min : request.centre - request.radius;
  const glm::dvec3 hi = box ? request.box_max : request.centre + request.radius;
  const std::string reach =
      " the world's reach (its bounds grown by " + std::to_string(grow) + " m on every side)";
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
  RegionChunks out;
  out.keys =
      box ? ChunksOfRange(range) : ChunksOfSphere(request.centre, request.radius, vs, cs, &range);
  if (out.keys.size() > max_chunks) {
    return Refuse(ErrorCode::kTooManyChunks, "the sphere meets " + std::to_string(out.keys.size()) +
                                                 " chunks of the world" + over);
  }
  out.focus = request.focus ? *request.focus : box ? (lo + hi) * 0.5 : request.centre;
  SortNearestFirst(&out.keys, out.focus, vs, cs);
  return out;
}

}  // namespace cave::protocol
