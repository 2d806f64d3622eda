#include "common/surface/boundary_face.h"

#include <algorithm>

namespace cave {

std::vector<BoundaryFace> CollectBoundaryFaces(const Octree& tree, const glm::ivec3& origin) {
  std::vector<BoundaryFace> faces;
  for (uint32_t id : tree.Leaves()) {
    const OctreeNode& n = tree.node(id);
    if (n.boundary_dir == 0) continue;
    const int s = tree.NodeSize(n);
    const glm::ivec3 lo = glm::ivec3(n.x, n.y, n.z) + origin;
    for (Direction d : kAllDirections) {
      if ((n.boundary_dir & DirectionFlag(d)) == 0) continue;
      const glm::ivec3 step = DirectionStep(d);
      const int axis = step.x != 0 ? 0 : (step.y != 0 ? 1 : 2);
      const bool positive = step[axis] > 0;
      BoundaryFace f;
      f.axis = static_cast<uint8_t>(axis);
      f.plane = lo[axis] + (positive ? s : 0);
      f.u0 = lo[(axis + 1) % 3];
      f.v0 = lo[(axis + 2) % 3];
      f.size = s;
      // Stone owners face out of the node (toward d), air owners into it.
      f.normal_positive = (n.material == Material::kStone) == positive;
      faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

uint64_t TotalArea(const std::vector<BoundaryFace>& faces) {
  uint64_t area = 0;
  for (const BoundaryFace& f : faces) area += static_cast<uint64_t>(f.size) * f.size;
  return area;
}

}  // namespace cave
