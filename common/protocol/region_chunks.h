// How a RegionRequest becomes the chunks that answer it: the one rule the server (what
// it streams) and every client (what it expects) apply, so both name the same chunks
// in the same order. protocol.proto's RegionRequest comment states the same contract
// for other implementations.
//
//  - Every coordinate must be finite; a box needs min <= max on every axis; a sphere's
//    radius must be >= 0 (radius 0 is legal: the chunks touching the centre point).
//  - The world's reach is its bounds grown on every side by their largest extent. The
//    region's bounding box (a box itself; a sphere's [centre - r, centre + r]) and the
//    focus, if given, must lie within the reach: anything beyond is a client bug, not a
//    position near the edge, and is BAD_REGION.
//  - The region is clipped to the world: of the chunks meeting it (common/chunk/region.h)
//    only those meeting the world's bounds are part of the answer. Outside them
//    everything is rock, so a region that reaches past the edge is answered with the
//    chunks inside it, and one wholly outside with none.
//  - After clipping, at most max_chunks chunks (TOO_MANY_CHUNKS; a sphere whose clipped
//    bounding box alone meets more than kSphereBoxFactor times that is refused without
//    enumerating it) and at most max_chunks held entries (TOO_MANY_CHUNKS).
//  - The chunks are ordered nearest-first to the focus (default: the region's centre),
//    ties by key (SortNearestFirst).
//  - Held entries: levels in 0..kMaxLevel and coarser masks within kAllNeighbours, else
//    BAD_REGION.
//
// Levels of detail (protocol.proto's RegionRequest states the same): a request with a
// LOD policy or explicit keys needs world.lod_supported (else BAD_REGION, saying so).
//  - With a policy (request.lod): the cover (common/chunk/lod_cover.h LodCover) of the
//    chunk range of the region's bounding box clipped to the world, with its coarser
//    masks and in its order (nearest-first to the focus by chunk centre, ties by key).
//    A bad policy is BAD_REGION; a cover over max_chunks chunks TOO_MANY_CHUNKS (its
//    work is bounded by max_chunks, not by the region).
//  - With keys (request.keys): no box, sphere or policy may be given (BAD_REGION); at
//    most max_chunks keys (TOO_MANY_CHUNKS); every level in 0..kMaxLevel and every key's
//    box within the world's reach (BAD_REGION); CoverOfKeys must accept them as a cover
//    (no overlap or repeat, 2:1 balance; else BAD_REGION). Not clipped. Ordered
//    nearest-first to the focus (default: the centre of the keys' bounding box).
// A plain request (neither) answers level-0 chunks with mask 0, as before levels existed.
//
// Thread safety: pure function.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "common/chunk/chunk_key.h"
#include "common/chunk/lod_cover.h"
#include "common/protocol/messages.h"

namespace cave::protocol {

// A sphere fills about pi / 6 of its bounding box, so one whose box meets more than this
// many times the limit is far over it anyway; the factor bounds the work of checking.
inline constexpr uint64_t kSphereBoxFactor = 8;

struct RegionChunks {
  // kUnspecified if the request is acceptable, else kBadRegion or kTooManyChunks with
  // `message` saying why (for people).
  ErrorCode error = ErrorCode::kUnspecified;
  std::string message;
  // The answer: each chunk's key (with level) and coarser mask, nearest-first to `focus`.
  std::vector<CoverChunk> chunks;
  glm::dvec3 focus{0.0};

  bool ok() const { return error == ErrorCode::kUnspecified; }
  // The chunks' keys, in the same order.
  std::vector<ChunkKey> Keys() const;
};

// The chunk set of `request` in `world` under a limit of `max_chunks` (> 0) chunks and
// held entries. Never asserts on the request's contents (they come from the network);
// `world` must have voxel_size > 0 and chunk_size > 0 (asserted).
RegionChunks ChunksOfRequest(const RegionRequest& request, const WorldInfo& world,
                             uint64_t max_chunks);

}  // namespace cave::protocol
