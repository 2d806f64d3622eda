// The voxel octree of thesis 3.2 (Table 3.1), stored as a pool of nodes.
//
// Geometry is integer: the root covers the lattice cube [0, N)^3 with N = 2^(D-1) voxels
// a side for thesis depth D (the root counts as depth 1, Table 3.8). A node at level l
// (root = 0, thesis depth = l + 1) has edge 2^(D-1-l) and an integer origin, so centre
// and length of Table 3.1 are derived exactly instead of stored as floats. Voxel
// (x, y, z) covers [x, x+1) x [y, y+1) x [z, z+1): half-open on the upper side, which
// settles the thesis's inconsistency between GETTREEINDEX (>= goes up, Fig. 3.6) and
// CONTAINS (<= is outside, Fig. 3.13) for points on a node's centre planes.
//
// Children are numbered as in Fig. 3.3 and Table 3.2 (y is up, z is front):
//   0 = (-x, +y, -z)  1 = (+x, +y, -z)  2 = (+x, +y, +z)  3 = (-x, +y, +z)
//   4 = (-x, -y, -z)  5 = (+x, -y, -z)  6 = (+x, -y, +z)  7 = (-x, -y, +z)
// A node's eight children are consecutive in the pool; a null child (the thesis's NULL
// pointer) is a node of material kNull, so a junction always has eight child slots.
//
// Thread safety: none internally; concurrent const access is safe.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cave {

enum class Material : uint8_t { kNull, kStone, kAir, kJunction };

// Face directions with the flag values of Table 3.4.
enum class Direction : uint8_t { kUp, kDown, kLeft, kRight, kFront, kBack };
inline constexpr std::array<Direction, 6> kAllDirections = {Direction::kUp,    Direction::kDown,
                                                            Direction::kLeft,  Direction::kRight,
                                                            Direction::kFront, Direction::kBack};
constexpr uint8_t DirectionFlag(Direction d) {
  return uint8_t{1} << static_cast<int>(d);
}
Direction Opposite(Direction d);
// Unit step of a direction: up = +y, left = -x, front = +z.
glm::ivec3 DirectionStep(Direction d);
// Table 3.2: the four children on a node's face in direction d.
const std::array<int, 4>& FaceChildren(Direction d);
// Child number of the octant (ux, uy, uz), each 1 for the upper half along its axis.
int ChildNumber(int ux, int uy, int uz);
// Inverse of ChildNumber: the octant bits (0 or 1 per axis) of child c.
glm::ivec3 ChildOctant(int c);

inline constexpr uint32_t kNoNode = 0xffffffffu;

struct OctreeNode {
  uint32_t children = kNoNode;   // first of eight consecutive child nodes, or kNoNode
  uint16_t x = 0, y = 0, z = 0;  // integer origin (minimum corner) in voxels
  uint8_t level = 0;             // 0 = root
  Material material = Material::kNull;
  uint8_t boundary_dir = 0;  // Table 3.4 flags of the faces this node owns (3.3)
  bool reached = false;      // visited by the air flood fill (3.3)
};

class Octree {
 public:
  static constexpr int kMinDepth = 1;
  static constexpr int kMaxDepth = 11;  // N <= 1024 keeps the uint16_t origins exact

  // An empty tree: a root with no children and material kNull (Fig. 3.9's start).
  // Precondition (asserted): kMinDepth <= depth <= kMaxDepth.
  explicit Octree(int depth);

  int depth() const { return depth_; }  // thesis depth D
  int voxels_per_side() const { return 1 << (depth_ - 1); }
  int leaf_level() const { return depth_ - 1; }
  int NodeSize(const OctreeNode& n) const { return 1 << (leaf_level() - n.level); }

  // Tree index of Fig. 3.6: one child number per level below the root, most
  // significant first, packed 3 bits per level (level 1 in the highest used bits).
  uint64_t TreeIndex(int x, int y, int z) const;
  // Inverse of TreeIndex: the voxel whose index is `index`.
  glm::ivec3 VoxelOf(uint64_t index) const;

  // CHECKEXISTS (Fig. 3.7): whether the voxel lies in a stone node already.
  bool ContainsStone(int x, int y, int z) const;

  // INSERTNODE (Fig. 3.9) of a stone leaf, then MERGE (Fig. 3.10) up the path.
  // Inserting a voxel that is already stone is a no-op.
  // The thesis's Fig. 3.9 never moves POINT_TO_OCTREE down the path; we do.
  void InsertStone(int x, int y, int z);

  // TRIM (Fig. 3.11): every null node becomes an air leaf.
  void Trim();

  // FIND_CONTAINS_NODEWITHDEPTH (Fig. 3.14): the deepest node containing the voxel
  // whose level is <= max_level (stops early at leaves). kNoNode outside the root.
  // (Fig. 3.13 tests CONTAINS on the parent instead of on each child; we descend by
  // the octant of the voxel, which is what it means.)
  uint32_t Locate(int x, int y, int z, int max_level) const;
  uint32_t LocateLeaf(int x, int y, int z) const { return Locate(x, y, z, leaf_level()); }

  // Neighbour leaves of `node` across its face in direction d (Table 3.2, Fig. 3.16):
  // the same-or-larger node found by Locate, or, if that is a junction, its leaves on
  // the facing side. Appends to *out; returns false if the face is on the root's
  // boundary (the neighbour is the outside). *lookups counts Locate calls.
  bool NeighbourLeaves(uint32_t node, Direction d, std::vector<uint32_t>* out,
                       uint64_t* lookups = nullptr) const;

  // Splits every leaf for which `must_split` holds into eight children of its material,
  // recursively, down to unit voxels (DESIGN.md: a chunk keeps the nodes within a band
  // of its faces at the finest level). Precondition: trimmed, no flood fill yet.
  template <typename Predicate>
  void Refine(const Predicate& must_split) {
    std::vector<uint32_t> stack = {root()};
    while (!stack.empty()) {
      const uint32_t id = stack.back();
      stack.pop_back();
      if (nodes_[id].children == kNoNode) {
        if (NodeSize(nodes_[id]) == 1 || !must_split(nodes_[id], NodeSize(nodes_[id]))) continue;
        const Material m = nodes_[id].material;
        const uint32_t first = AllocateChildren(id);
        for (int c = 0; c < 8; ++c) nodes_[first + c].material = m;
      }
      for (int c = 0; c < 8; ++c) stack.push_back(nodes_[id].children + c);
    }
  }

  const OctreeNode& node(uint32_t id) const { return nodes_[id]; }
  OctreeNode& mutable_node(uint32_t id) { return nodes_[id]; }
  static constexpr uint32_t root() { return 0; }

  // Live leaves in depth-first child order (a canonical order).
  std::vector<uint32_t> Leaves() const;
  // Live nodes (junctions and leaves, not freed slots).
  uint64_t CountNodes() const;

 private:
  uint32_t AllocateChildren(uint32_t parent);
  void FreeChildren(uint32_t parent);
  void CollectFacing(uint32_t id, Direction facing, std::vector<uint32_t>* out) const;

  int depth_;
  std::vector<OctreeNode> nodes_;
  std::vector<uint32_t> free_blocks_;  // first ids of freed 8-node blocks, reused first
};

}  // namespace cave
