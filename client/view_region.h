// The region a simulated game client asks for around its position: a sphere of radius
// R (metres) centred on it, with the focus at the centre so the nearest chunks come
// first. The centre is clamped into the world's bounds and the radius shrunk to fit
// inside the bounds grown by one chunk (minus kViewRegionSlack, so rounding in centre +-
// radius cannot step outside): the server would clip a larger sphere to the world
// anyway (common/protocol/region_chunks.h), and recorded manifests keep these regions.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "common/chunk/chunk_key.h"
#include "common/chunk/lod_cover.h"
#include "common/protocol/messages.h"

namespace cave {

inline constexpr double kViewRegionSlack = 0.01;  // metres
// More than any view radius meets; the server's own limit applies on top.
inline constexpr uint64_t kMaxViewChunks = 50000;
// The largest view radius of a level-of-detail view (load, record --lod), metres: more
// than any world's extent at 0.5 m voxels; the server's chunk cap applies on top.
inline constexpr double kMaxLodViewRadius = 8192;

struct ViewRegion {
  protocol::RegionRequest request;  // sphere, focus = centre, empty held list
  std::vector<CoverChunk> chunks;   // its chunk set (region_chunks.h) with masks, key order
  std::vector<ChunkKey> keys;       // the same keys
};

// The view region of `position` in `world` with request id `id`; with `lod` (a
// level-of-detail policy's level starts, lod_cover.h) the request asks for the cover of
// that sphere around the position instead, its radius shrunk only to stay within the
// world's reach rather than the bounds grown by one chunk. Preconditions (asserted): radius > 0 and
// finite, world.voxel_size > 0, world.chunk_size > 0. A policy the shared rule refuses
// gives no chunks (the server would refuse the request: check the policy first).
ViewRegion MakeViewRegion(const protocol::WorldInfo& world, const glm::dvec3& position,
                          double radius, uint32_t id,
                          const std::optional<std::vector<double>>& lod = std::nullopt);

}  // namespace cave
