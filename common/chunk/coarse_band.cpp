#include "common/chunk/coarse_band.h"

#include <algorithm>
#include <cassert>
#include <string>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "common/chunk/component_cleanup.h"

namespace cave {
namespace {

// Sets bits [lo, hi) of a row of 64-bit words.
void SetRun(uint64_t* row, int lo, int hi) {
  for (int x = lo; x < hi;) {
    const int w = x >> 6, first = x & 63, n = std::min(64 - first, hi - x);
    row[w] |= (n == 64 ? ~uint64_t{0} : ((uint64_t{1} << n) - 1)) << first;
    x += n;
  }
}

// The 32 bits of a row starting at bit `start` (which may be negative or run past the
// row: bits outside it read 0).
uint64_t Bits32(const uint64_t* row, int words, int start) {
  if (start <= -32 || start >= 64 * words) return 0;
  if (start < 0) return (row[0] << -start) & 0xffffffffull;
  const int w = start >> 6, shift = start & 63;
  uint64_t bits = row[w] >> shift;
  if (shift > 32 && w + 1 < words) bits |= row[w + 1] << (64 - shift);
  return bits & 0xffffffffull;
}

// Bit i of v becomes bits 2i and 2i + 1 (the coarser voxel's two finer ones along x).
uint64_t Doubled(uint64_t v) {
  v = (v | v << 16) & 0x0000ffff0000ffffull;
  v = (v | v << 8) & 0x00ff00ff00ff00ffull;
  v = (v | v << 4) & 0x0f0f0f0f0f0f0f0full;
  v = (v | v << 2) & 0x3333333333333333ull;
  v = (v | v << 1) & 0x5555555555555555ull;
  return v | v << 1;
}

}  // namespace

int CoarseBandWidth(const WorldSpec& spec) {
  return spec.smooth_iterations + 2 + (spec.surface_projection ? 1 : 0);
}

Status LodSupported(const WorldSpec& spec) {
  // A chunk next to a coarser chunk reads 2W + 1 voxels into its neighbours (its deep
  // margin, chunk_pipeline.h), and a coarser chunk it does not touch is at least
  // chunk_size voxels away with a band 2W deep: the band must stay out of that reach.
  const int width = CoarseBandWidth(spec);
  const int reach = 4 * width + 1;
  if (reach >= spec.chunk_size) {
    return Unexpected("levels of detail need chunk_size > 4 * band width + 1 = " +
                      std::to_string(reach) + " voxels (band width = smooth_iterations + 2" +
                      (spec.surface_projection ? " + 1 with surface_projection" : "") +
                      "); this world has chunk_size " + std::to_string(spec.chunk_size));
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
  // Each coarser neighbour's box grown by the band's width, in the window's voxels and
  // clipped to it; the coarser level's final classification is needed over their union
  // only (computing it is most of a banded chunk's cost).
  struct BandBox {
    glm::ivec3 lo, hi;
  };
  BandBox boxes[26];
  int count = 0;
  glm::ivec3 need_lo = size, need_hi(0);
  const glm::ivec3 chunk(key.x, key.y, key.z);
  for (int bit = 0; bit < 26; ++bit) {
    if ((coarser_mask >> bit & 1) == 0) continue;
    // The coarser chunk that holds the same-level cell in that direction.
    const glm::ivec3 n = chunk + NeighbourDirection(bit);
    const glm::ivec3 parent = ChunkKey(n.x, n.y, n.z, key.level).Parent().Origin(chunk_size);
    const glm::ivec3 lo = glm::max((parent - width) * 2 - origin, glm::ivec3(0));
    const glm::ivec3 hi = glm::min((parent + chunk_size + width) * 2 - origin, size);
    if (glm::any(glm::greaterThanEqual(lo, hi))) continue;
    boxes[count++] = {lo, hi};
    need_lo = glm::min(need_lo, lo);
    need_hi = glm::max(need_hi, hi);
  }
  if (count == 0) return;
  // The coarse voxels of that union's bounding box (window offsets are even: origin is).
  const glm::ivec3 clo = need_lo / 2, chi = (need_hi + 1) / 2;
  ClassifyFinal(field.AtLevel(key.level + 1), origin / 2 + clo, chi - clo, halo, &scratch->coarse,
                stats);
  const VoxelGrid& coarse = scratch->coarse;
  // The band's bits, a run per box row.
  for (int b = 0; b < count; ++b) {
    const BandBox& box = boxes[b];
    for (int z = box.lo.z; z < box.hi.z; ++z)
      for (int y = box.lo.y; y < box.hi.y; ++y) SetRun(band->MutableRow(y, z), box.lo.x, box.hi.x);
  }
  // Each window row takes the coarse row (y / 2, z / 2), every bit doubled, where the
  // band is set: 32 coarse bits make one 64-bit word.
  const int words = window->words_per_row(), coarse_words = coarse.words_per_row();
  for (int z = need_lo.z; z < need_hi.z; ++z)
    for (int y = need_lo.y; y < need_hi.y; ++y) {
      const uint64_t* in_band = band->Row(y, z);
      const uint64_t* from = coarse.Row(y / 2 - clo.y, z / 2 - clo.z);
      uint64_t* row = window->MutableRow(y, z);
      for (int w = 0; w < words; ++w) {
        if (in_band[w] == 0) continue;
        const uint64_t doubled = Doubled(Bits32(from, coarse_words, 32 * w - clo.x));
        row[w] = (row[w] & ~in_band[w]) | (doubled & in_band[w]);
      }
    }
}

}  // namespace cave
