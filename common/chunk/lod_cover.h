// The level-of-detail cover of a region (DESIGN.md, Levels of detail): chunks of mixed
// levels that tile a range of level-0 chunks, coarser with distance from a focus, with
// neighbours at most one level apart, and for each chunk the mask of its coarser
// neighbours (part of what the chunk's bytes depend on, so it travels with the chunk).
//
// The rule, which the server, the client and the offline tool share:
//  1. Top-down, from level L = policy.level_start.size(): a level-l cell meeting the range
//     is one chunk if l == 0, or if it lies wholly inside the range and the distance from
//     the focus to its AABB is >= level_start[l - 1]; otherwise it splits into its 8
//     children (those meeting the range go on). A cell's AABB is the closed box
//     [k, k + 1] * voxel_size * chunk_size * 2^l metres per axis (chunk_key.h).
//  2. 2:1 balance over 26-adjacency: while two chunks that touch (share a face, an edge or
//     a corner) differ by two levels or more, the coarser one splits. The result is the
//     coarsest balanced cover that refines step 1's (splits happen only where forced).
//  3. coarser_mask: bit NeighbourBit(d) is set iff the same-level cell key + d lies in a
//     cover chunk of level key.level + 1. After step 2 no neighbour is coarser than that.
//  4. Order: nearest-first by the distance from the focus to the chunk centre, ties by
//     ChunkKey order (a total order: the result does not depend on how it was computed).
//
// Thread safety: pure functions over caller-owned values.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/base/expected.h"
#include "common/chunk/chunk_key.h"
#include "common/chunk/region.h"

namespace cave {

// Neighbour directions and their bits (NeighbourBit, NeighbourDirection, kAllNeighbours)
// are chunk_key.h's, shared with the coarse band (coarse_band.h) that reads the masks.

// Where each level may begin.
struct LodPolicy {
  glm::dvec3 focus{0.0};  // metres
  // level_start[i]: the distance in metres from the focus at which level i + 1 may begin.
  // Strictly increasing, finite, > 0, at most kMaxLevel entries. Empty: all level 0.
  std::vector<double> level_start;
};

// Checks a policy (it may come from untrusted input): a finite focus and level_start as
// documented above. The failure says which entry is wrong and why.
Status CheckLodPolicy(const LodPolicy& policy);

struct CoverChunk {
  ChunkKey key;  // with its level
  // Bit NeighbourBit(d) set iff the same-level cell key + d lies in a cover chunk of
  // level key.level + 1 (a coarser neighbour). Cells outside the cover are not coarser.
  uint32_t coarser_mask = 0;
  friend auto operator<=>(const CoverChunk&, const CoverChunk&) = default;
};

// The cover of the level-0 range `region` by the rule above. An empty range gives an
// empty cover. Fails (nothing else happens) if the policy is invalid (CheckLodPolicy),
// voxel_size is not finite and > 0, chunk_size <= 0, the range does not lie within int32,
// or the cover would have more than max_chunks chunks. The work is bounded by max_chunks,
// not by the range: at most about 8 * max_chunks cells are built before failing.
Expected<std::vector<CoverChunk>> LodCover(const ChunkRange& region, const LodPolicy& policy,
                                           double voxel_size, int chunk_size, uint64_t max_chunks);

// The explicit form (replaying a cover someone chose): checks that the keys' levels are
// in 0..kMaxLevel, that no two keys overlap (nor repeat) and that any two that touch
// differ by at most one level, then computes each one's coarser_mask by rule 3 (the keys
// are the whole cover). The result keeps the input order. Fails naming the first
// offending key(s). Work: at most 8 hash look-ups per key and level above it.
Expected<std::vector<CoverChunk>> CoverOfKeys(const std::vector<ChunkKey>& keys);

}  // namespace cave
