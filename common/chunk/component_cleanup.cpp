#include "common/chunk/component_cleanup.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <vector>

#include <glm/common.hpp>

namespace cave {

void FlipSmallComponents(VoxelGrid* grid, bool material, int extent, const glm::ivec3& window_lo,
                         const glm::ivec3& window_size, const glm::ivec3& count_lo,
                         const glm::ivec3& count_size, CleanupStats* stats) {
  const glm::ivec3 lo = window_lo, hi = window_lo + window_size;  // [lo, hi)
  assert(lo.x >= 0 && lo.y >= 0 && lo.z >= 0);
  assert(hi.x <= grid->nx() && hi.y <= grid->ny() && hi.z <= grid->nz());
  VoxelGrid seen(grid->nx(), grid->ny(), grid->nz(), false);
  std::vector<glm::ivec3> component, stack;
  static constexpr std::array<std::array<int, 3>, 6> kSteps = {
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  auto on_border = [&](const glm::ivec3& v) {
    return v.x == lo.x || v.y == lo.y || v.z == lo.z || v.x == hi.x - 1 || v.y == hi.y - 1 ||
           v.z == hi.z - 1;
  };
  for (int z = lo.z; z < hi.z; ++z) {
    for (int y = lo.y; y < hi.y; ++y) {
      for (int x = lo.x; x < hi.x; ++x) {
        if (seen.Get(x, y, z) || grid->Get(x, y, z) != material) continue;
        // Collect the component (scan order makes (x, y, z) its smallest voxel in z, y, x
        // order, which is the one that counts it).
        component.clear();
        stack.assign(1, glm::ivec3(x, y, z));
        seen.Set(x, y, z, true);
        bool touches_border = false;
        glm::ivec3 bmin(x, y, z), bmax(x, y, z);
        while (!stack.empty()) {
          const glm::ivec3 v = stack.back();
          stack.pop_back();
          component.push_back(v);
          touches_border = touches_border || on_border(v);
          bmin = glm::min(bmin, v);
          bmax = glm::max(bmax, v);
          for (const auto& s : kSteps) {
            const glm::ivec3 w = v + glm::ivec3(s[0], s[1], s[2]);
            if (w.x < lo.x || w.y < lo.y || w.z < lo.z || w.x >= hi.x || w.y >= hi.y ||
                w.z >= hi.z) {
              continue;
            }
            if (seen.Get(w.x, w.y, w.z) || grid->Get(w.x, w.y, w.z) != material) continue;
            seen.Set(w.x, w.y, w.z, true);
            stack.push_back(w);
          }
        }
        const glm::ivec3 span = bmax - bmin + 1;
        if (touches_border || span.x >= extent || span.y >= extent || span.z >= extent) continue;
        for (const glm::ivec3& v : component) grid->Set(v.x, v.y, v.z, !material);
        if (stats != nullptr) {
          ++stats->components_flipped;
          stats->voxels_flipped += component.size();
          const glm::ivec3 c(x, y, z), cl = count_lo, ch = count_lo + count_size;
          if (c.x >= cl.x && c.y >= cl.y && c.z >= cl.z && c.x < ch.x && c.y < ch.y && c.z < ch.z) {
            ++stats->components_counted;
          }
        }
      }
    }
  }
}

}  // namespace cave
