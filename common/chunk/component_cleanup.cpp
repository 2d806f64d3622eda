#include "common/chunk/component_cleanup.h"

#include <algorithm>
#include <cassert>
#include <vector>

#include <glm/common.hpp>

namespace cave {

void FlipSmallComponents(VoxelGrid* grid, bool material, int extent, const glm::ivec3& window_lo,
                         const glm::ivec3& window_size, const glm::ivec3& count_lo,
                         const glm::ivec3& count_size, CleanupStats* stats) {
  const glm::ivec3 lo = window_lo, n = window_size;
  assert(lo.x >= 0 && lo.y >= 0 && lo.z >= 0);
  assert(lo.x + n.x <= grid->nx() && lo.y + n.y <= grid->ny() && lo.z + n.z <= grid->nz());
  // The window as one byte per voxel (bit 0: of `material`, bit 1: seen), indexed
  // x + n.x * (y + n.y * z): flat indices make the search several times faster than
  // bit lookups with coordinates.
  const size_t sx = 1, sy = static_cast<size_t>(n.x), sz = sy * static_cast<size_t>(n.y);
  std::vector<uint8_t> cell(sz * static_cast<size_t>(n.z));
  size_t i = 0;
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        cell[i++] = grid->Get(lo.x + x, lo.y + y, lo.z + z) == material ? 1 : 0;
      }
  // One material only: the single component (if any) fills the window and touches its
  // border, so nothing flips. Most of a world's windows are solid rock.
  const size_t ones = static_cast<size_t>(std::count(cell.begin(), cell.end(), uint8_t{1}));
  if (ones == 0 || ones == cell.size()) return;
  // Voxels that are certainly in a kept component (bit 2): runs along x of `extent` or
  // more, and runs touching the window's x ends. A search that reaches one of them, the
  // border, or a span of `extent` stops early and marks what it saw as kept; so the big
  // masses (the rock around a cave) are never searched voxel by voxel.
  for (size_t row = 0; row < cell.size(); row += sy) {
    int x = 0;
    while (x < n.x) {
      if ((cell[row + x] & 1) == 0) {
        ++x;
        continue;
      }
      int end = x;
      while (end < n.x && (cell[row + end] & 1) != 0) ++end;
      if (end - x >= extent || x == 0 || end == n.x) {
        for (int k = x; k < end; ++k) cell[row + k] |= 4;
      }
      x = end;
    }
  }
  std::vector<uint32_t> component, stack;
  for (size_t start = 0; start < cell.size(); ++start) {
    if (cell[start] != 1) continue;  // not the material, seen, or known to be kept
    component.clear();
    stack.assign(1, static_cast<uint32_t>(start));
    cell[start] |= 2;
    bool kept = false;
    glm::ivec3 bmin(n), bmax(-1);
    while (!stack.empty() && !kept) {
      const uint32_t v = stack.back();
      stack.pop_back();
      component.push_back(v);
      const int x = static_cast<int>(v % sy), y = static_cast<int>((v / sy) % n.y),
                z = static_cast<int>(v / sz);
      bmin = glm::min(bmin, glm::ivec3(x, y, z));
      bmax = glm::max(bmax, glm::ivec3(x, y, z));
      const glm::ivec3 span = bmax - bmin + 1;
      kept = x == 0 || y == 0 || z == 0 || x == n.x - 1 || y == n.y - 1 || z == n.z - 1 ||
             span.x >= extent || span.y >= extent || span.z >= extent;
      auto visit = [&](bool inside, size_t w) {
        if (!inside || (cell[w] & 1) == 0) return;
        if ((cell[w] & 4) != 0) kept = true;  // joins a component known to be kept
        if ((cell[w] & 6) != 0) return;
        cell[w] |= 2;
        stack.push_back(static_cast<uint32_t>(w));
      };
      visit(x > 0, v - sx);
      visit(x < n.x - 1, v + sx);
      visit(y > 0, v - sy);
      visit(y < n.y - 1, v + sy);
      visit(z > 0, v - sz);
      visit(z < n.z - 1, v + sz);
    }
    if (kept) {
      // Everything this search reached belongs to a kept component.
      for (uint32_t v : component) cell[v] |= 4;
      for (uint32_t v : stack) cell[v] |= 4;
      continue;
    }
    for (uint32_t v : component) {
      grid->Set(lo.x + static_cast<int>(v % sy), lo.y + static_cast<int>((v / sy) % n.y),
                lo.z + static_cast<int>(v / sz), !material);
    }
    if (stats != nullptr) {
      ++stats->components_flipped;
      stats->voxels_flipped += component.size();
      // Scan order makes `start` the component's smallest voxel in (z, y, x) order,
      // the one that counts it.
      const glm::ivec3 c =
          lo + glm::ivec3(static_cast<int>(start % sy), static_cast<int>((start / sy) % n.y),
                          static_cast<int>(start / sz));
      const glm::ivec3 cl = count_lo, ch = count_lo + count_size;
      if (c.x >= cl.x && c.y >= cl.y && c.z >= cl.z && c.x < ch.x && c.y < ch.y && c.z < ch.z) {
        ++stats->components_counted;
      }
    }
  }
}

}  // namespace cave
