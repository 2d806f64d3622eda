// A uniform grid over the world's bounds that finds the primitives near a box
// (World::PrimitivesNear): each cell lists the primitives whose bounds meet it, in
// compressed rows (one offset per cell, then the indices), so a query touches only the
// cells under its box.
//
// Cell size: the median of the boxes' largest sides (a typical primitive then meets a
// few cells, and a chunk-sized query a few cells too), doubled until the grid has at
// most kMaxCells cells and the rows hold at most kMaxEntries indices, so memory stays
// under ~80 MB whatever the input.
//
// Thread safety: immutable after construction; Query() may be called from any number
// of threads at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/world/world.h"

namespace cave {

class PrimitiveIndex {
 public:
  static constexpr size_t kMaxCells = size_t{1} << 22;
  static constexpr size_t kMaxEntries = size_t{1} << 24;

  // Indexes `boxes` (box i stands for primitive i) over `bounds`. Preconditions
  // (asserted): every box is finite, has lo <= hi and lies inside `bounds`; at most
  // 2^32 - 1 boxes.
  PrimitiveIndex(std::vector<Aabb> boxes, const Aabb& bounds);

  // Replaces *out with the indices of the boxes that meet `box` (closed intervals, as
  // Aabb::Intersects), ascending and unique. Empty for a box outside the bounds or with
  // NaN coordinates.
  void Query(const Aabb& box, std::vector<uint32_t>* out) const;

  double cell_size() const { return cell_; }
  glm::ivec3 dims() const { return dims_; }
  size_t cells() const { return static_cast<size_t>(dims_.x) * dims_.y * dims_.z; }
  size_t entries() const { return items_.size(); }

 private:
  glm::ivec3 CellOf(const glm::dvec3& p) const;  // clamped into the grid
  size_t CellIndex(int x, int y, int z) const;

  std::vector<Aabb> boxes_;
  Aabb bounds_;
  double cell_ = 1.0;
  glm::ivec3 dims_{1};
  std::vector<uint32_t> start_;  // cells() + 1 offsets into items_
  std::vector<uint32_t> items_;
};

}  // namespace cave
