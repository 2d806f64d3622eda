#include "common/octree/octree.h"

#include <algorithm>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "common/noise/prng.h"

namespace cave {
namespace {

TEST(OctreeChildNumbering, MatchesFigure33AndTable32) {
  // Fig. 3.3 / Fig. 3.6: child 0 is (-x, +y, -z), 2 is (+x, +y, +z), 4 is (-x, -y, -z).
  EXPECT_EQ(ChildNumber(0, 1, 0), 0);
  EXPECT_EQ(ChildNumber(1, 1, 0), 1);
  EXPECT_EQ(ChildNumber(1, 1, 1), 2);
  EXPECT_EQ(ChildNumber(0, 1, 1), 3);
  EXPECT_EQ(ChildNumber(0, 0, 0), 4);
  EXPECT_EQ(ChildNumber(1, 0, 0), 5);
  EXPECT_EQ(ChildNumber(1, 0, 1), 6);
  EXPECT_EQ(ChildNumber(0, 0, 1), 7);
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 o = ChildOctant(c);
    EXPECT_EQ(ChildNumber(o.x, o.y, o.z), c);
  }
  // Table 3.2: the children on each face lie on that side.
  for (Direction d : kAllDirections) {
    const glm::ivec3 step = DirectionStep(d);
    for (int c : FaceChildren(d)) {
      const glm::ivec3 o = ChildOctant(c);
      for (int a = 0; a < 3; ++a) {
        if (step[a] != 0) {
          EXPECT_EQ(o[a], step[a] > 0 ? 1 : 0);
        }
      }
    }
    EXPECT_EQ(DirectionStep(Opposite(d)), -step);
  }
}

TEST(OctreeTreeIndex, RoundTripsEveryVoxel) {
  const Octree tree(5);  // 16^3
  std::set<uint64_t> seen;
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const uint64_t index = tree.TreeIndex(x, y, z);
        EXPECT_EQ(tree.VoxelOf(index), glm::ivec3(x, y, z));
        seen.insert(index);
      }
  EXPECT_EQ(seen.size(), 4096u);  // a bijection onto 0..4095
  EXPECT_EQ(*seen.rbegin(), 4095u);
  // The first digit is the root's child: voxel (0, 15, 0) is in child 0 all the way down.
  EXPECT_EQ(tree.TreeIndex(0, 15, 0), 0u);
  EXPECT_EQ(tree.TreeIndex(0, 0, 0), 04444u);  // child 4 on every level (octal digits)
}

// Walks the tree checking the structural invariants after insertion and trim.
void CheckInvariants(const Octree& tree) {
  std::vector<uint32_t> stack = {Octree::root()};
  while (!stack.empty()) {
    const OctreeNode& n = tree.node(stack.back());
    stack.pop_back();
    EXPECT_NE(n.material, Material::kNull) << "null node survived the trim";
    if (n.children == kNoNode) {
      EXPECT_NE(n.material, Material::kJunction);
      continue;
    }
    EXPECT_EQ(n.material, Material::kJunction);
    bool all_leaves = true;
    Material first = tree.node(n.children).material;
    bool uniform = true;
    for (int c = 0; c < 8; ++c) {
      const OctreeNode& child = tree.node(n.children + c);
      EXPECT_EQ(child.level, n.level + 1);
      const glm::ivec3 o = ChildOctant(c);
      const int half = tree.NodeSize(n) / 2;
      EXPECT_EQ(child.x, n.x + o.x * half);
      EXPECT_EQ(child.y, n.y + o.y * half);
      EXPECT_EQ(child.z, n.z + o.z * half);
      all_leaves = all_leaves && child.children == kNoNode;
      uniform = uniform && child.material == first;
      stack.push_back(n.children + c);
    }
    EXPECT_FALSE(all_leaves && uniform) << "mergeable siblings left at level " << int(n.level);
  }
}

TEST(OctreeInsert, MergesAndTrimsToAValidTreeInAnyOrder) {
  // A random stone set, inserted in two different orders, gives the same leaves.
  Prng rng(7);
  std::vector<glm::ivec3> stone;
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        if (x < 8 || rng.Below(3) == 0) stone.push_back({x, y, z});  // half full: merges
  Octree a(5), b(5);
  for (const glm::ivec3& v : stone) a.InsertStone(v.x, v.y, v.z);
  std::reverse(stone.begin(), stone.end());
  for (const glm::ivec3& v : stone) b.InsertStone(v.x, v.y, v.z);
  a.Trim();
  b.Trim();
  CheckInvariants(a);
  CheckInvariants(b);
  auto describe = [](const Octree& t) {
    std::vector<std::tuple<int, int, int, int, Material>> out;
    for (uint32_t id : t.Leaves()) {
      const OctreeNode& n = t.node(id);
      out.emplace_back(n.x, n.y, n.z, n.level, n.material);
    }
    return out;
  };
  EXPECT_EQ(describe(a), describe(b));
  // The x < 8 half is one merged stone node of edge 8.
  const uint32_t id = a.Locate(0, 0, 0, a.leaf_level());
  EXPECT_EQ(a.node(id).material, Material::kStone);
  EXPECT_EQ(a.NodeSize(a.node(id)), 8);
}

TEST(OctreeLocate, AgreesWithBruteForceVoxelLookup) {
  Prng rng(11);
  std::set<std::tuple<int, int, int>> stone;
  Octree tree(5);
  for (int i = 0; i < 1500; ++i) {
    const int x = static_cast<int>(rng.Below(16)), y = static_cast<int>(rng.Below(16)),
              z = static_cast<int>(rng.Below(16));
    stone.insert({x, y, z});
    tree.InsertStone(x, y, z);
  }
  tree.Trim();
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const uint32_t id = tree.LocateLeaf(x, y, z);
        ASSERT_NE(id, kNoNode);
        const OctreeNode& n = tree.node(id);
        const int s = tree.NodeSize(n);
        EXPECT_TRUE(x >= n.x && x < n.x + s && y >= n.y && y < n.y + s && z >= n.z && z < n.z + s);
        EXPECT_EQ(n.material == Material::kStone, stone.count({x, y, z}) == 1);
        EXPECT_EQ(tree.ContainsStone(x, y, z), stone.count({x, y, z}) == 1);
      }
  EXPECT_EQ(tree.Locate(-1, 0, 0, tree.leaf_level()), kNoNode);
  EXPECT_EQ(tree.Locate(0, 16, 0, tree.leaf_level()), kNoNode);
}

TEST(OctreeNeighbours, FindsEveryFaceNeighbourAcrossLevels) {
  // One stone voxel in an otherwise empty tree: the big air leaves around it must see
  // it (and only touching leaves) as neighbours.
  Octree tree(4);  // 8^3
  tree.InsertStone(3, 3, 3);
  tree.Trim();
  for (uint32_t id : tree.Leaves()) {
    const OctreeNode& n = tree.node(id);
    const int s = tree.NodeSize(n);
    for (Direction d : kAllDirections) {
      std::vector<uint32_t> nb;
      const bool inside = tree.NeighbourLeaves(id, d, &nb);
      const glm::ivec3 step = DirectionStep(d);
      const int axis = step.x != 0 ? 0 : (step.y != 0 ? 1 : 2);
      const int lo[3] = {n.x, n.y, n.z};
      const int face = step[axis] > 0 ? lo[axis] + s : lo[axis];
      EXPECT_EQ(inside, face > 0 && face < 8);
      // Brute force: every leaf whose face touches ours over positive area.
      size_t expected = 0;
      for (uint32_t other : tree.Leaves()) {
        const OctreeNode& m = tree.node(other);
        const int t = tree.NodeSize(m);
        const int mlo[3] = {m.x, m.y, m.z};
        const int mface = step[axis] > 0 ? mlo[axis] : mlo[axis] + t;
        if (mface != face) continue;
        bool overlap = true;
        for (int a = 0; a < 3; ++a) {
          if (a == axis) continue;
          overlap = overlap && std::max(lo[a], mlo[a]) < std::min(lo[a] + s, mlo[a] + t);
        }
        if (overlap) {
          ++expected;
          EXPECT_NE(std::find(nb.begin(), nb.end(), other), nb.end());
        }
      }
      EXPECT_EQ(nb.size(), expected);
    }
  }
}

}  // namespace
}  // namespace cave
