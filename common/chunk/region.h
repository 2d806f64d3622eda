// The chunks of a region of the world: the one rule that the server (what it streams),
// the client (what it expects) and `cave-client generate` (what it builds offline)
// share, so that all three name the same set of chunks for the same region.
//
// A chunk (x, y, z) covers [x, x + 1) * S metres on each axis, S = voxel_size *
// chunk_size (chunk_key.h); its AABB below is the closed box [x * S, (x + 1) * S].
//  - Box [min, max] (metres): per axis every chunk from floor(min / voxel_size /
//    chunk_size) to floor(max / voxel_size / chunk_size), inclusive.
//  - Sphere (centre c, radius r): the chunks of the box [c - r, c + r] whose AABB comes
//    within distance r of c (the nearest point of the AABB is at most r from c).
// Streaming order: nearest-first by the distance from a focus point to the chunk
// centre, ties broken by key order.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/chunk/chunk_key.h"

namespace cave {

// An inclusive range of chunk keys per axis. 64-bit so that the range of any finite box
// of up to 10^15 m at 1 cm voxels can be computed and checked before anything is built.
struct ChunkRange {
  glm::i64vec3 lo{0}, hi{0};
  // Number of chunks in the range; 0 if inverted on any axis. Saturates at UINT64_MAX.
  uint64_t Count() const;
};

// The chunks in both ranges (empty if they do not meet).
ChunkRange Intersect(const ChunkRange& a, const ChunkRange& b);

// The chunk range of the box [min, max] in metres. Preconditions (asserted): finite
// coordinates, voxel_size > 0, chunk_size > 0. An inverted axis gives an empty range.
ChunkRange ChunkRangeOfBox(const glm::dvec3& min, const glm::dvec3& max, double voxel_size,
                           int chunk_size);

// Every chunk meeting the box, in ascending key order (ChunkKey's operator<=>: x, then
// y, then z). Preconditions (asserted): as ChunkRangeOfBox, and the range lies within
// int32. The caller bounds the count first (ChunkRangeOfBox(...).Count()): the result
// is materialised.
std::vector<ChunkKey> ChunksOfBox(const glm::dvec3& min, const glm::dvec3& max, double voxel_size,
                                  int chunk_size);

// Every chunk of `range`, in ascending key order. Precondition (asserted): the range lies
// within int32; the caller bounds its Count() first.
std::vector<ChunkKey> ChunksOfRange(const ChunkRange& range);

// Every chunk whose AABB is within `radius` of `centre`, in ascending key order; with
// `clip`, only those inside it. Preconditions (asserted): finite centre, radius >= 0
// and finite, the range of the bounding box [centre - radius, centre + radius] (clipped)
// within int32. The work is that range's chunk count: bound it first.
std::vector<ChunkKey> ChunksOfSphere(const glm::dvec3& centre, double radius, double voxel_size,
                                     int chunk_size, const ChunkRange* clip = nullptr);

// Squared distance (metres^2) from `point` to the centre of chunk `key`, at its level
// (the chunk's side is voxel_size * chunk_size * 2^level).
double SquaredDistanceToChunkCentre(const ChunkKey& key, const glm::dvec3& point, double voxel_size,
                                    int chunk_size);

// Sorts *keys nearest-first to `focus` (SquaredDistanceToChunkCentre), ties by key order;
// a total order, so the result does not depend on the input order.
void SortNearestFirst(std::vector<ChunkKey>* keys, const glm::dvec3& focus, double voxel_size,
                      int chunk_size);

}  // namespace cave
