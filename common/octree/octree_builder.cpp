#include "common/octree/octree_builder.h"

#include <array>
#include <vector>

namespace cave {
namespace {

// The scan-line fill over voxels with a per-voxel sample cache.
class ScanLineFill {
 public:
  ScanLineFill(int n, const VoxelClassifier& is_stone, Octree* tree, OctreeBuildStats* stats)
      : n_(n),
        is_stone_(is_stone),
        tree_(tree),
        stats_(stats),
        sampled_(n, n, n),
        stone_(n, n, n),
        filled_(n, n, n) {}

  void SeedFromOutside() {
    // Every border voxel touches the outside stone; push them all.
    for (int a = 0; a < n_; ++a) {
      for (int b = 0; b < n_; ++b) {
        Push(0, a, b);
        Push(n_ - 1, a, b);
        Push(a, 0, b);
        Push(a, n_ - 1, b);
        Push(a, b, 0);
        Push(a, b, n_ - 1);
      }
    }
  }

  void Run() {
    while (!stack_.empty()) {
      const auto [x, y, z] = stack_.back();
      stack_.pop_back();
      if (filled_.Get(x, y, z) || !Stone(x, y, z)) continue;
      int xl = x, xr = x;
      while (xl > 0 && !filled_.Get(xl - 1, y, z) && Stone(xl - 1, y, z)) --xl;
      while (xr + 1 < n_ && !filled_.Get(xr + 1, y, z) && Stone(xr + 1, y, z)) ++xr;
      for (int xi = xl; xi <= xr; ++xi) {
        filled_.Set(xi, y, z, true);
        tree_->InsertStone(xi, y, z);
        ++stats_->stone_voxels_inserted;
      }
      ScanRow(xl, xr, y - 1, z);
      ScanRow(xl, xr, y + 1, z);
      ScanRow(xl, xr, y, z - 1);
      ScanRow(xl, xr, y, z + 1);
    }
  }

  // Classifies what the fill never looked at; unreached stone is floating rock.
  void CountFloatingRock() {
    for (int z = 0; z < n_; ++z)
      for (int y = 0; y < n_; ++y)
        for (int x = 0; x < n_; ++x) {
          if (sampled_.Get(x, y, z)) continue;
          ++stats_->diagnostic_samples;
          if (is_stone_(x, y, z)) ++stats_->floating_rock_voxels_removed;
        }
  }

 private:
  void Push(int x, int y, int z) { stack_.push_back({x, y, z}); }

  bool Stone(int x, int y, int z) {
    if (!sampled_.Get(x, y, z)) {
      sampled_.Set(x, y, z, true);
      ++stats_->samples;
      stone_.Set(x, y, z, is_stone_(x, y, z));
    }
    return stone_.Get(x, y, z);
  }

  // Pushes one seed per run of unfilled stone in row (y, z) over [xl, xr].
  void ScanRow(int xl, int xr, int y, int z) {
    if (y < 0 || z < 0 || y >= n_ || z >= n_) return;
    bool in_run = false;
    for (int x = xl; x <= xr; ++x) {
      const bool open = !filled_.Get(x, y, z) && Stone(x, y, z);
      if (open && !in_run) Push(x, y, z);
      in_run = open;
    }
  }

  int n_;
  const VoxelClassifier& is_stone_;
  Octree* tree_;
  OctreeBuildStats* stats_;
  VoxelGrid sampled_, stone_, filled_;
  std::vector<std::array<int, 3>> stack_;
};

}  // namespace

Octree BuildOctree(int depth, const VoxelClassifier& is_stone, bool count_floating_rock,
                   OctreeBuildStats* stats) {
  Octree tree(depth);
  OctreeBuildStats local;
  ScanLineFill fill(tree.voxels_per_side(), is_stone, &tree, &local);
  fill.SeedFromOutside();
  fill.Run();
  if (count_floating_rock) fill.CountFloatingRock();
  tree.Trim();
  if (stats != nullptr) *stats = local;
  return tree;
}

VoxelGrid Rasterize(const Octree& tree) {
  const int n = tree.voxels_per_side();
  VoxelGrid grid(n, n, n, false);
  for (uint32_t id : tree.Leaves()) {
    const OctreeNode& node = tree.node(id);
    if (node.material == Material::kStone) {
      grid.FillCube(node.x, node.y, node.z, tree.NodeSize(node), true);
    }
  }
  return grid;
}

}  // namespace cave
