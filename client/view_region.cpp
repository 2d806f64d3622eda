#include "client/view_region.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/common.hpp>

#include "common/protocol/region_chunks.h"

namespace cave {

ViewRegion MakeViewRegion(const protocol::WorldInfo& world, const glm::dvec3& position,
                          double radius, uint32_t id) {
  assert(radius > 0 && std::isfinite(radius));
  assert(world.voxel_size > 0 && world.chunk_size > 0);
  const double margin = world.voxel_size * world.chunk_size;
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
  // The chunk set by the server's rule (clipped to the world), in key order.
  v.keys = protocol::ChunksOfRequest(v.request, world, kMaxViewChunks).Keys();
  std::sort(v.keys.begin(), v.keys.end());
  return v;
}

}  // namespace cave
