#include "common/chunk/coarse_band.h"

#include <algorithm>
#include <cassert>
#include <string>

#include <glm/common.hpp>

#include "common/chunk/component_cleanup.h"

namespace cave {

int CoarseBandWidth(const WorldSpec& spec) {
  return spec.smooth_iterations + 2 + (spec.surface_projection ? 1 : 0);
}

Status LodSupported(const WorldSpec& spec) {
  const int margin = spec.smooth_iterations + 2;
  const int reach = 2 * margin + CoarseBandWidth(spec) + 1;
  if (reach >= spec.chunk_size) {
    return Unexpected(
        "levels of detail need chunk_size > 2 * (smooth_iterations + 2) + band width + 1 = " +
        std::to_string(reach) + " voxels; this world has chunk_size " +
        std::to_string(spec.chunk_size));
  }
  return OkStatus();
}

void ClassifyFinal(const WorldField& field, const glm::ivec3& lo, const glm::ivec3& size, int halo,
                   VoxelGrid* out, ClassifyStats* stats) {
  // The chunk pipeline's Cleanup on a box grown by 2H: the stone pass is right for the
  // box grown by H, the air pass on that for the box itself.
  thread_local VoxelGrid raw;
  const glm::ivec3 grown = size + 4 * halo;
  field.Classify(lo - 2 * halo, grown, &raw, stats);
  CleanupStats ignored;
  FlipSmallComponents(&raw, true, halo, glm::ivec3(0), grown, glm::ivec3(2 * halo), size, &ignored);
  FlipSmallComponents(&raw, false, halo, glm::ivec3(halo), grown - 2 * halo, glm::ivec3(2 * halo),
                      size, &ignored);
  out->AssignBox(raw, glm::ivec3(2 * halo), size);
}

void ApplyCoarseBand(const WorldField& field, const ChunkKey& key, uint32_t coarser_mask,
                     int chunk_size, int width, int halo, const glm::ivec3& origin,
                     VoxelGrid* window, VoxelGrid* band, CoarseBandScratch* scratch,
                     ClassifyStats* stats) {
  assert(coarser_mask != 0 && key.level < kMaxLevel);
  assert(origin.x % 2 == 0 && origin.y % 2 == 0 && origin.z % 2 == 0);
  const glm::ivec3 size(window->nx(), window->ny(), window->nz());
  band->Assign(size.x, size.y, size.z, false);
  // The coarser level's final classification over the coarse voxels the window meets.
  const glm::ivec3 clo = origin / 2, csize = (size + 1) / 2;
  ClassifyFinal(field.AtLevel(key.level + 1), clo, csize, halo, &scratch->coarse, stats);
  const VoxelGrid& coarse = scratch->coarse;
  const glm::ivec3 chunk(key.x, key.y, key.z);
  for (int bit = 0; bit < 26; ++bit) {
    if ((coarser_mask >> bit & 1) == 0) continue;
    // The coarser chunk that holds the same-level cell in that direction.
    const glm::ivec3 n = chunk + NeighbourDirection(bit);
    const ChunkKey parent = ChunkKey(n.x, n.y, n.z, key.level).Parent();
    const glm::ivec3 box_lo = parent.Origin(chunk_size) - width;  // coarse voxels
    const glm::ivec3 box_hi = parent.Origin(chunk_size) + chunk_size + width;
    // The same box in the window's voxels, clipped to the window.
    const glm::ivec3 lo = glm::max(box_lo * 2 - origin, glm::ivec3(0));
    const glm::ivec3 hi = glm::min(box_hi * 2 - origin, size);
    for (int z = lo.z; z < hi.z; ++z)
      for (int y = lo.y; y < hi.y; ++y)
        for (int x = lo.x; x < hi.x; ++x) {
          if (band->Get(x, y, z)) continue;
          band->Set(x, y, z, true);
          window->Set(x, y, z, coarse.Get(x / 2, y / 2, z / 2));
        }
  }
}

}  // namespace cave
