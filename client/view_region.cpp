#include "client/view_region.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/common.hpp>

#include "common/protocol/region_chunks.h"

namespace cave {

ViewRegion MakeViewRegion(const protocol::WorldInfo& world, const glm::dvec3& position,
                          double radius, uint32_t id,
                          const std::optional<std::vector<double>>& lod) {
  assert(radius > 0 && std::isfinite(radius));
  assert(world.voxel_size > 0 && world.chunk_size > 0);
  // A level-0 view stays within the bounds grown by one chunk; a cover's view may reach
  // as far as the world's reach (region_chunks.h: the bounds grown by their largest
  // extent), since the server clips it to the world and its far part is coarse.
  const glm::dvec3 extent = world.bounds_max - world.bounds_min;
  const double margin = lod ? std::max({extent.x, extent.y, extent.z})
                            : world.voxel_size * world.chunk_size;
  const glm::dvec3 lo = world.bounds_min - margin, hi = world.bounds_max + margin;
  const glm::dvec3 centre = glm::clamp(position, world.bounds_min, world.bounds_max);
  // The centre is inside the bounds, so at least one chunk (minus the slack) fits.
  double r = radius;
  for (int a = 0; a < 3; ++a) {
    r = std::min({r, centre[a] - lo[a] - kViewRegionSlack, hi[a] - centre[a] - kViewRegionSlack});
  }
  ViewRegion v;
  v.request.request_id = id;
  v.request.kind = protocol::RegionRequest::Kind::kSphere;
  v.request.centre = centre;
  v.request.radius = r;
  v.request.focus = centre;
  v.request.lod = lod;
  // The chunk set by the server's rule (clipped to the world), in key order.
  v.chunks = protocol::ChunksOfRequest(v.request, world, kMaxViewChunks).chunks;
  std::sort(v.chunks.begin(), v.chunks.end(),
            [](const CoverChunk& a, const CoverChunk& b) { return a.key < b.key; });
  for (const CoverChunk& c : v.chunks) v.keys.push_back(c.key);
  return v;
}

}  // namespace cave
