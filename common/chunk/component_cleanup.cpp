#include "common/chunk/component_cleanup.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <vector>

#include <glm/common.hpp>

namespace cave {

namespace {

// One bit per voxel of the window, rows along x padded to whole words (as VoxelGrid).
struct WindowBits {
  glm::ivec3 n{0};
  int words = 0;  // per row
  std::vector<uint64_t> bits;

  void Reset(const glm::ivec3& size) {
    n = size;
    words = (size.x + 63) / 64;
    bits.assign(static_cast<size_t>(words) * size.y * size.z, 0);
  }
  uint64_t* Row(int y, int z) { return bits.data() + (static_cast<size_t>(z) * n.y + y) * words; }
  bool Get(int x, int y, int z) const {
    return (bits[(static_cast<size_t>(z) * n.y + y) * words + (x >> 6)] >> (x & 63)) & 1;
  }
  void Set(int x, int y, int z) {
    bits[(static_cast<size_t>(z) * n.y + y) * words + (x >> 6)] |= uint64_t{1} << (x & 63);
  }
};

// Copies voxels [x0, x0 + n) of a padded row into a padded row starting at bit 0.
void ExtractRow(const uint64_t* src, int x0, int n, uint64_t* dst) {
  const int words = (n + 63) / 64, shift = x0 & 63;
  const uint64_t* s = src + (x0 >> 6);
  const int src_words = (x0 + n + 63) / 64 - (x0 >> 6);
  for (int w = 0; w < words; ++w) {
    uint64_t v = s[w] >> shift;
    if (shift != 0 && w + 1 < src_words) v |= s[w + 1] << (64 - shift);
    dst[w] = v;
  }
  if (n % 64 != 0) dst[words - 1] &= (uint64_t{1} << (n % 64)) - 1;
}

// Sets bits [begin, end) of a padded row.
void SetRange(uint64_t* row, int begin, int end) {
  for (int w = begin >> 6; w <= (end - 1) >> 6; ++w) {
    const int a = std::max(begin - w * 64, 0), b = std::min(end - w * 64, 64);
    const uint64_t hi = b == 64 ? ~uint64_t{0} : (uint64_t{1} << b) - 1;
    row[w] |= hi & (~uint64_t{0} << a);
  }
}

// Scratch of one thread, reused from call to call.
struct CleanupScratch {
  WindowBits material, kept, seen;
  std::vector<uint32_t> component, stack;
};

}  // namespace

void FlipSmallComponents(VoxelGrid* grid, bool material, int extent, const glm::ivec3& window_lo,
                         const glm::ivec3& window_size, const glm::ivec3& count_lo,
                         const glm::ivec3& count_size, CleanupStats* stats) {
  const glm::ivec3 lo = window_lo, n = window_size;
  assert(lo.x >= 0 && lo.y >= 0 && lo.z >= 0);
  assert(lo.x + n.x <= grid->nx() && lo.y + n.y <= grid->ny() && lo.z + n.z <= grid->nz());
  assert(n.x < 1024 && n.y < 1024 && n.z < 1024);  // voxels pack into 10 bits per axis
  thread_local CleanupScratch scratch;
  WindowBits& m = scratch.material;
  m.Reset(n);
  // The window's voxels of `material`, word by word.
  bool any = false, all = true;  // of `material`
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y) {
      uint64_t* row = m.Row(y, z);
      ExtractRow(grid->Row(lo.y + y, lo.z + z), lo.x, n.x, row);
      for (int w = 0; w < m.words; ++w) {
        const uint64_t valid =
            w == m.words - 1 && n.x % 64 != 0 ? (uint64_t{1} << (n.x % 64)) - 1 : ~uint64_t{0};
        if (!material) row[w] = ~row[w] & valid;
        any = any || row[w] != 0;
        all = all && row[w] == valid;
      }
    }
  // One material only: the single component (if any) fills the window and touches its
  // border, so nothing flips. Most of a world's windows are solid rock.
  if (!any || all) return;
  // Voxels certainly in a kept component: runs along x of `extent` or more, runs
  // touching the window's x ends, and every voxel on the window's border. A search that
  // reaches one of them, the border, or a span of `extent` stops early and marks what
  // it saw as kept; so the big masses (the rock around a cave) are never searched voxel
  // by voxel.
  WindowBits& k = scratch.kept;
  k.Reset(n);
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y) {
      const uint64_t* row = m.Row(y, z);
      uint64_t* keep = k.Row(y, z);
      if (y == 0 || z == 0 || y == n.y - 1 || z == n.z - 1) {
        std::copy(row, row + m.words, keep);
        continue;
      }
      // Runs of ones in the row, found a word at a time.
      int x = 0;
      while (x < n.x) {
        // Next one at or after x.
        int w = x >> 6;
        uint64_t word = row[w] & (~uint64_t{0} << (x & 63));
        while (word == 0 && ++w < m.words) word = row[w];
        if (word == 0) break;
        const int start = w * 64 + std::countr_zero(word);
        // Next zero at or after start.
        w = start >> 6;
        word = ~row[w] & (~uint64_t{0} << (start & 63));
        while (word == 0 && ++w < m.words) word = ~row[w];
        const int end = word == 0 ? n.x : std::min(n.x, w * 64 + std::countr_zero(word));
        if (end - start >= extent || start == 0 || end == n.x) {
          SetRange(keep, start, end);
        }
        x = end;
      }
    }
  WindowBits& seen = scratch.seen;
  seen.Reset(n);
  std::vector<uint32_t>& component = scratch.component;
  std::vector<uint32_t>& stack = scratch.stack;
  const auto pack = [](int x, int y, int z) {
    return static_cast<uint32_t>(x) | static_cast<uint32_t>(y) << 10 |
           static_cast<uint32_t>(z) << 20;
  };
  for (int z = 1; z < n.z - 1; ++z)
    for (int y = 1; y < n.y - 1; ++y) {
      const uint64_t* row = m.Row(y, z);
      const uint64_t* keep = k.Row(y, z);
      const uint64_t* done = seen.Row(y, z);
      for (int w = 0; w < m.words; ++w) {
        // Material voxels not known to be kept and not searched yet.
        for (uint64_t open = row[w] & ~keep[w] & ~done[w]; open != 0; open &= open - 1) {
          const int sx = w * 64 + std::countr_zero(open);
          if (seen.Get(sx, y, z) || k.Get(sx, y, z)) continue;  // reached by a search since
          component.clear();
          stack.assign(1, pack(sx, y, z));
          seen.Set(sx, y, z);
          bool kept = false;
          glm::ivec3 bmin(n), bmax(-1);
          while (!stack.empty() && !kept) {
            const uint32_t v = stack.back();
            stack.pop_back();
            component.push_back(v);
            const int vx = static_cast<int>(v & 1023), vy = static_cast<int>((v >> 10) & 1023),
                      vz = static_cast<int>(v >> 20);
            bmin = glm::min(bmin, glm::ivec3(vx, vy, vz));
            bmax = glm::max(bmax, glm::ivec3(vx, vy, vz));
            const glm::ivec3 span = bmax - bmin + 1;
            kept = vx == 0 || vy == 0 || vz == 0 || vx == n.x - 1 || vy == n.y - 1 ||
                   vz == n.z - 1 || span.x >= extent || span.y >= extent || span.z >= extent;
            auto visit = [&](bool inside, int x, int yy, int zz) {
              if (!inside || !m.Get(x, yy, zz)) return;
              if (k.Get(x, yy, zz)) {
                kept = true;  // joins a component known to be kept
                return;
              }
              if (seen.Get(x, yy, zz)) return;
              seen.Set(x, yy, zz);
              stack.push_back(pack(x, yy, zz));
            };
            visit(vx > 0, vx - 1, vy, vz);
            visit(vx < n.x - 1, vx + 1, vy, vz);
            visit(vy > 0, vx, vy - 1, vz);
            visit(vy < n.y - 1, vx, vy + 1, vz);
            visit(vz > 0, vx, vy, vz - 1);
            visit(vz < n.z - 1, vx, vy, vz + 1);
          }
          if (kept) {
            // Everything this search reached belongs to a kept component.
            for (uint32_t v : component) k.Set(v & 1023, (v >> 10) & 1023, v >> 20);
            for (uint32_t v : stack) k.Set(v & 1023, (v >> 10) & 1023, v >> 20);
            continue;
          }
          for (uint32_t v : component) {
            grid->Set(lo.x + static_cast<int>(v & 1023), lo.y + static_cast<int>((v >> 10) & 1023),
                      lo.z + static_cast<int>(v >> 20), !material);
          }
          if (stats != nullptr) {
            ++stats->components_flipped;
            stats->voxels_flipped += component.size();
            // Scan order makes (sx, y, z) the component's smallest voxel in (z, y, x)
            // order, the one that counts it.
            const glm::ivec3 c = lo + glm::ivec3(sx, y, z);
            const glm::ivec3 cl = count_lo, ch = count_lo + count_size;
            if (c.x >= cl.x && c.y >= cl.y && c.z >= cl.z && c.x < ch.x && c.y < ch.y &&
                c.z < ch.z) {
              ++stats->components_counted;
            }
          }
        }
      }
    }
}

}  // namespace cave
