#include "common/octree/octree.h"

#include <cassert>

namespace cave {
namespace {

// Octant bits (ux | uy << 1 | uz << 2) -> child number of Fig. 3.3.
constexpr std::array<int, 8> kOctantToChild = {4, 5, 0, 1, 7, 6, 3, 2};
constexpr std::array<int, 8> kChildToOctant = {2, 3, 7, 6, 0, 1, 5, 4};

// Table 3.2, indexed by Direction.
constexpr std::array<std::array<int, 4>, 6> kFaceChildren = {{
    {0, 1, 2, 3},  // UP
    {4, 5, 6, 7},  // DOWN
    {0, 3, 4, 7},  // LEFT
    {1, 2, 5, 6},  // RIGHT
    {2, 3, 6, 7},  // FRONT
    {0, 1, 4, 5},  // BACK
}};

}  // namespace

Direction Opposite(Direction d) {
  static constexpr std::array<Direction, 6> kOpposite = {Direction::kDown,  Direction::kUp,
                                                         Direction::kRight, Direction::kLeft,
                                                         Direction::kBack,  Direction::kFront};
  return kOpposite[static_cast<int>(d)];
}

glm::ivec3 DirectionStep(Direction d) {
  static constexpr std::array<std::array<int, 3>, 6> kStep = {
      {{0, 1, 0}, {0, -1, 0}, {-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, -1}}};
  const auto& s = kStep[static_cast<int>(d)];
  return {s[0], s[1], s[2]};
}

const std::array<int, 4>& FaceChildren(Direction d) {
  return kFaceChildren[static_cast<int>(d)];
}

int ChildNumber(int ux, int uy, int uz) {
  return kOctantToChild[ux | (uy << 1) | (uz << 2)];
}

glm::ivec3 ChildOctant(int c) {
  const int o = kChildToOctant[c];
  return {o & 1, (o >> 1) & 1, (o >> 2) & 1};
}

Octree::Octree(int depth) : depth_(depth) {
  assert(depth >= kMinDepth && depth <= kMaxDepth);
  nodes_.emplace_back();  // the root: level 0, origin 0, material kNull
}

uint64_t Octree::TreeIndex(int x, int y, int z) const {
  uint64_t index = 0;
  for (int bit = leaf_level() - 1; bit >= 0; --bit) {
    index = (index << 3) |
            static_cast<uint64_t>(ChildNumber((x >> bit) & 1, (y >> bit) & 1, (z >> bit) & 1));
  }
  return index;
}

glm::ivec3 Octree::VoxelOf(uint64_t index) const {
  glm::ivec3 v(0);
  for (int bit = leaf_level() - 1; bit >= 0; --bit) {
    const glm::ivec3 o = ChildOctant(static_cast<int>((index >> (3 * bit)) & 7));
    v += o << bit;
  }
  return v;
}

bool Octree::ContainsStone(int x, int y, int z) const {
  const uint32_t id = Locate(x, y, z, leaf_level());
  return id != kNoNode && nodes_[id].material == Material::kStone;
}

uint32_t Octree::AllocateChildren(uint32_t parent) {
  uint32_t first;
  if (!free_blocks_.empty()) {
    first = free_blocks_.back();
    free_blocks_.pop_back();
  } else {
    first = static_cast<uint32_t>(nodes_.size());
    nodes_.resize(nodes_.size() + 8);
  }
  const OctreeNode p = nodes_[parent];
  const int half = NodeSize(p) / 2;
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 o = ChildOctant(c);
    OctreeNode& n = nodes_[first + c];
    n = OctreeNode{};
    n.level = static_cast<uint8_t>(p.level + 1);
    n.x = static_cast<uint16_t>(p.x + o.x * half);
    n.y = static_cast<uint16_t>(p.y + o.y * half);
    n.z = static_cast<uint16_t>(p.z + o.z * half);
  }
  nodes_[parent].children = first;
  nodes_[parent].material = Material::kJunction;
  return first;
}

void Octree::FreeChildren(uint32_t parent) {
  const uint32_t first = nodes_[parent].children;
  assert(first != kNoNode);
  for (int c = 0; c < 8; ++c) assert(nodes_[first + c].children == kNoNode);
  free_blocks_.push_back(first);
  nodes_[parent].children = kNoNode;
}

void Octree::InsertStone(int x, int y, int z) {
  assert(x >= 0 && y >= 0 && z >= 0 && x < voxels_per_side() && y < voxels_per_side() &&
         z < voxels_per_side());
  // Walk down, creating the path (Fig. 3.9); remember it for the merge.
  std::array<uint32_t, kMaxDepth> path{};
  uint32_t id = root();
  for (int level = 0; level < leaf_level(); ++level) {
    if (nodes_[id].material == Material::kStone) return;  // already inside a stone node
    if (nodes_[id].children == kNoNode) AllocateChildren(id);
    path[level] = id;
    const int bit = leaf_level() - 1 - level;
    id = nodes_[id].children + ChildNumber((x >> bit) & 1, (y >> bit) & 1, (z >> bit) & 1);
  }
  if (nodes_[id].material == Material::kStone) return;
  nodes_[id].material = Material::kStone;
  // MERGE (Fig. 3.10): collapse full stone sibling sets from the bottom up.
  for (int level = leaf_level() - 1; level >= 0; --level) {
    const uint32_t parent = path[level];
    const uint32_t first = nodes_[parent].children;
    for (int c = 0; c < 8; ++c) {
      if (nodes_[first + c].material != Material::kStone) return;
    }
    FreeChildren(parent);
    nodes_[parent].material = Material::kStone;
  }
}

void Octree::Trim() {
  std::vector<uint32_t> stack = {root()};
  while (!stack.empty()) {
    const uint32_t id = stack.back();
    stack.pop_back();
    OctreeNode& n = nodes_[id];
    if (n.material == Material::kNull) {
      n.material = Material::kAir;
    } else if (n.material == Material::kJunction) {
      for (int c = 0; c < 8; ++c) stack.push_back(n.children + c);
    }
  }
}

uint32_t Octree::Locate(int x, int y, int z, int max_level) const {
  const int n = voxels_per_side();
  if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= n) return kNoNode;
  uint32_t id = root();
  while (nodes_[id].children != kNoNode && nodes_[id].level < max_level) {
    const int bit = leaf_level() - 1 - nodes_[id].level;
    id = nodes_[id].children + ChildNumber((x >> bit) & 1, (y >> bit) & 1, (z >> bit) & 1);
  }
  return id;
}

void Octree::CollectFacing(uint32_t id, Direction facing, std::vector<uint32_t>* out) const {
  const OctreeNode& n = nodes_[id];
  if (n.children == kNoNode) {
    out->push_back(id);
    return;
  }
  for (int c : FaceChildren(facing)) CollectFacing(n.children + c, facing, out);
}

bool Octree::NeighbourLeaves(uint32_t id, Direction d, std::vector<uint32_t>* out,
                             uint64_t* lookups) const {
  const OctreeNode& n = nodes_[id];
  const int s = NodeSize(n);
  const glm::ivec3 step = DirectionStep(d);
  // A voxel just across the face: for +axis steps the first voxel past the far side.
  const glm::ivec3 probe =
      glm::ivec3(n.x, n.y, n.z) +
      glm::ivec3(step.x > 0 ? s : step.x, step.y > 0 ? s : step.y, step.z > 0 ? s : step.z);
  if (lookups != nullptr) ++*lookups;
  const uint32_t next = Locate(probe.x, probe.y, probe.z, n.level);
  if (next == kNoNode) return false;
  // The neighbour's side that faces us is the one opposite to d.
  CollectFacing(next, Opposite(d), out);
  return true;
}

std::vector<uint32_t> Octree::Leaves() const {
  std::vector<uint32_t> leaves;
  std::vector<uint32_t> stack = {root()};
  while (!stack.empty()) {
    const uint32_t id = stack.back();
    stack.pop_back();
    if (nodes_[id].children == kNoNode) {
      leaves.push_back(id);
    } else {
      for (int c = 7; c >= 0; --c) stack.push_back(nodes_[id].children + c);
    }
  }
  return leaves;
}

uint64_t Octree::CountNodes() const {
  uint64_t count = 0;
  std::vector<uint32_t> stack = {root()};
  while (!stack.empty()) {
    const uint32_t id = stack.back();
    stack.pop_back();
    ++count;
    if (nodes_[id].children != kNoNode) {
      for (int c = 0; c < 8; ++c) stack.push_back(nodes_[id].children + c);
    }
  }
  return count;
}

}  // namespace cave
