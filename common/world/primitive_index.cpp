#include "common/world/primitive_index.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

namespace cave {
namespace {

// Cells per axis for a cell size, as doubles (a first guess can overflow an int).
glm::dvec3 DimsFor(const Aabb& bounds, double cell) {
  return glm::max(glm::dvec3(1.0), glm::ceil((bounds.hi - bounds.lo) / cell));
}

[[maybe_unused]] bool IsFinite(const glm::dvec3& v) {  // for assertions
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

PrimitiveIndex::PrimitiveIndex(std::vector<Aabb> boxes, const Aabb& bounds)
    : boxes_(std::move(boxes)), bounds_(bounds) {
  assert(boxes_.size() < std::numeric_limits<uint32_t>::max());
  assert(IsFinite(bounds_.lo) && IsFinite(bounds_.hi));
  std::vector<double> sides;
  for (const Aabb& b : boxes_) {
    assert(IsFinite(b.lo) && IsFinite(b.hi) && glm::all(glm::lessThanEqual(b.lo, b.hi)));
    assert(glm::all(glm::lessThanEqual(bounds_.lo, b.lo)) &&
           glm::all(glm::lessThanEqual(b.hi, bounds_.hi)));
    const glm::dvec3 size = b.hi - b.lo;
    sides.push_back(std::max({size.x, size.y, size.z}));
  }
  if (!sides.empty()) {
    std::nth_element(sides.begin(), sides.begin() + sides.size() / 2, sides.end());
    cell_ = sides[sides.size() / 2];
  }
  if (!(cell_ > 0.0)) {  // points only (or no boxes): one cell over the bounds
    const glm::dvec3 size = bounds_.hi - bounds_.lo;
    cell_ = std::max({size.x, size.y, size.z, 1.0});
  }
  for (;; cell_ *= 2.0) {
    const glm::dvec3 d = DimsFor(bounds_, cell_);
    if (d.x * d.y * d.z > static_cast<double>(kMaxCells)) continue;
    dims_ = glm::ivec3(d);
    uint64_t entries = 0;
    for (const Aabb& b : boxes_) {
      const glm::ivec3 span = CellOf(b.hi) - CellOf(b.lo) + 1;
      entries += static_cast<uint64_t>(span.x) * span.y * span.z;
    }
    if (entries <= kMaxEntries) break;
  }

  // Compressed rows: count per cell, prefix sums, then fill in box order, so every row
  // is ascending.
  start_.assign(cells() + 1, 0);
  const auto for_cells = [&](const Aabb& b, auto&& f) {
    const glm::ivec3 lo = CellOf(b.lo), hi = CellOf(b.hi);
    for (int z = lo.z; z <= hi.z; ++z) {
      for (int y = lo.y; y <= hi.y; ++y) {
        for (int x = lo.x; x <= hi.x; ++x) f(CellIndex(x, y, z));
      }
    }
  };
  for (const Aabb& b : boxes_) for_cells(b, [&](size_t c) { ++start_[c + 1]; });
  for (size_t c = 0; c < cells(); ++c) start_[c + 1] += start_[c];
  items_.resize(start_.back());
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < boxes_.size(); ++i) {
    for_cells(boxes_[i], [&](size_t c) { items_[fill[c]++] = static_cast<uint32_t>(i); });
  }
}

glm::ivec3 PrimitiveIndex::CellOf(const glm::dvec3& p) const {
  // Clamped as doubles first, so that far or infinite points convert safely.
  const glm::dvec3 f = glm::floor((p - bounds_.lo) / cell_);
  return glm::ivec3(glm::clamp(f, glm::dvec3(0.0), glm::dvec3(dims_ - 1)));
}

size_t PrimitiveIndex::CellIndex(int x, int y, int z) const {
  return (static_cast<size_t>(z) * dims_.y + y) * dims_.x + x;
}

void PrimitiveIndex::Query(const Aabb& box, std::vector<uint32_t>* out) const {
  out->clear();
  if (!box.Intersects(bounds_)) return;  // also false for NaN
  const glm::ivec3 lo = CellOf(box.lo), hi = CellOf(box.hi);
  for (int z = lo.z; z <= hi.z; ++z) {
    for (int y = lo.y; y <= hi.y; ++y) {
      for (int x = lo.x; x <= hi.x; ++x) {
        const size_t c = CellIndex(x, y, z);
        for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
          if (boxes_[items_[k]].Intersects(box)) out->push_back(items_[k]);
        }
      }
    }
  }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

}  // namespace cave
