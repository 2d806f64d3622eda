#include "common/octree/flood_fill.h"

#include <bit>
#include <cassert>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

namespace cave {
namespace {

// Squared distance from the centre of voxel t to the box [lo, lo + s)^3, in
// half-voxel units so that it stays an exact integer.
int64_t DistanceSquared2(const glm::ivec3& t, const OctreeNode& n, int s) {
  int64_t d2 = 0;
  const int c[3] = {2 * t.x + 1, 2 * t.y + 1, 2 * t.z + 1};
  const int lo[3] = {2 * n.x, 2 * n.y, 2 * n.z};
  for (int a = 0; a < 3; ++a) {
    const int hi = lo[a] + 2 * s;
    const int64_t d = c[a] < lo[a] ? lo[a] - c[a] : (c[a] > hi ? c[a] - hi : 0);
    d2 += d * d;
  }
  return d2;
}

bool OutsideIsStone(const Octree& tree, uint32_t id, Direction d,
                    const OutsideClassifier& outside) {
  if (!outside) return true;
  const OctreeNode& n = tree.node(id);
  assert(tree.NodeSize(n) == 1 && "air leaves on a chunk border must be unit voxels");
  return outside(glm::ivec3(n.x, n.y, n.z) + DirectionStep(d));
}

}  // namespace

uint32_t NearestAirLeaf(const Octree& tree, const glm::ivec3& target) {
  uint32_t best = kNoNode;
  int64_t best_d2 = std::numeric_limits<int64_t>::max();
  for (uint32_t id : tree.Leaves()) {
    const OctreeNode& n = tree.node(id);
    if (n.material != Material::kAir) continue;
    const int64_t d2 = DistanceSquared2(target, n, tree.NodeSize(n));
    if (d2 < best_d2) {
      best_d2 = d2;
      best = id;
    }
  }
  return best;
}

FloodFillStats FloodFillAir(Octree* tree, const std::vector<uint32_t>& seeds,
                            const OutsideClassifier& outside) {
  FloodFillStats stats;
  std::deque<uint32_t> queue;
  for (uint32_t seed : seeds) {
    if (seed == kNoNode) continue;
    OctreeNode& n = tree->mutable_node(seed);
    if (n.material != Material::kAir || n.children != kNoNode || n.reached) continue;
    n.reached = true;
    queue.push_back(seed);
  }
  stats.seeded = !queue.empty();
  std::vector<uint32_t> next;
  while (!queue.empty()) {
    const uint32_t id = queue.front();
    queue.pop_front();
    ++stats.reached_air_nodes;
    for (Direction d : kAllDirections) {
      next.clear();
      if (!tree->NeighbourLeaves(id, d, &next, &stats.octree_lookups)) {
        if (OutsideIsStone(*tree, id, d, outside)) {
          tree->mutable_node(id).boundary_dir |= DirectionFlag(d);  // against the outside
        }
        continue;
      }
      for (uint32_t nid : next) {
        OctreeNode& nb = tree->mutable_node(nid);
        if (nb.material == Material::kAir) {
          if (!nb.reached) {
            nb.reached = true;
            queue.push_back(nid);
          }
        } else if (nb.level < tree->node(id).level) {
          tree->mutable_node(id).boundary_dir |= DirectionFlag(d);  // larger stone: ours
        } else {
          nb.boundary_dir |= DirectionFlag(Opposite(d));  // same size or smaller: theirs
        }
      }
    }
  }
  for (uint32_t id : tree->Leaves()) {
    OctreeNode& n = tree->mutable_node(id);
    if (n.material == Material::kAir && !n.reached) {
      n.material = Material::kStone;
      ++stats.air_pocket_nodes;
      const uint64_t s = static_cast<uint64_t>(tree->NodeSize(n));
      stats.air_pocket_voxels_filled += s * s * s;
    }
    if (n.boundary_dir != 0) {
      if (n.material == Material::kStone) {
        ++stats.outside_boundary_nodes;
      } else {
        ++stats.inside_boundary_nodes;
      }
      stats.boundary_faces += static_cast<uint64_t>(std::popcount(n.boundary_dir));
    }
  }
  return stats;
}

}  // namespace cave
