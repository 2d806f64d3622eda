// WorldField's point rule over arrays (IsStoneAtLattice and its PointScratch,
// world_field.h), apart from the voxel classification of world_field.cpp: the surface
// projection's batches (surface_projection.h) and the one-point rule they match.

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/distribution/bias.h"
#include "common/distribution/bias_batch.h"
#include "common/distribution/shape_distance.h"
#include "common/distribution/shape_distance_batch.h"
#include "common/speleothem/speleothem_field.h"
#include "common/world/voxel_box.h"
#include "common/world/world_field.h"

namespace cave {
namespace {

// The voxel holding lattice point `l` (floor per axis) in *voxel; false for a point
// outside the int32 voxel range or not finite (the outside of the world: stone).
// The vector is built whole: writing its components one by one through memory and
// reading it back whole stalled store forwarding (the batch's hottest line, perf).
inline bool LatticeVoxel(const glm::dvec3& l, glm::ivec3* voxel) {
  const double fx = std::floor(l.x), fy = std::floor(l.y), fz = std::floor(l.z);
  constexpr double kLimit = 2147483647.0;
  if (!(std::abs(fx) < kLimit && std::abs(fy) < kLimit && std::abs(fz) < kLimit)) {
    return false;  // also NaN
  }
  *voxel = glm::ivec3(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz));
  return true;
}

// PointScratch's entry of a cell: a multiplicative hash of the three coordinates, top 12
// bits (4096 entries).
size_t PointSlot(const glm::ivec3& v) {
  const uint32_t h = static_cast<uint32_t>(v.x) * 0x9E3779B1u ^
                     static_cast<uint32_t>(v.y) * 0x85EBCA77u ^
                     static_cast<uint32_t>(v.z) * 0xC2B2AE3Du;
  return h >> 20;
}

}  // namespace

bool WorldField::IsStoneAtLattice(const glm::dvec3& lattice) const {
  glm::ivec3 voxel;
  if (!LatticeVoxel(lattice, &voxel)) return true;
  std::vector<uint32_t> candidates;
  world_.PrimitivesNear(VoxelBoxMetres(voxel, glm::ivec3(1), voxel_size_), &candidates);
  return EvaluatePoint(lattice, candidates, nullptr);
}

void WorldField::FillPointEntry(const glm::ivec3& cell, PointScratch* s,
                                PointScratch::Entry* e) const {
  // The cell's cube in doubles (cell * 8 + 8 may not fit an int); it holds every voxel
  // cube of the cell, so the primitives meeting a voxel's are among these.
  constexpr double kCell = 1 << PointScratch::kCellShift;
  const glm::dvec3 lo = glm::dvec3(cell) * kCell;
  world_.PrimitivesNear({lo * voxel_size_, (lo + kCell) * voxel_size_}, &s->near);
  const glm::dvec3 centre = (lo + 0.5 * kCell) * voxel_size_;
  const double r = 0.5 * kCell * voxel_size_ * std::sqrt(3.0) * (1.0 + kSlack);
  e->candidates.clear();
  e->formations.clear();
  for (uint32_t c : s->near) {
    const WorldPrimitive& prim = world_.primitives()[c];
    Aabb box;
    ShapeBounds(prim.shape, &box.lo, &box.hi);
    if (const SpeleothemField* f = world_.Speleothems(c)) e->formations.push_back({box, f});
    const double reach = NormalisedDistanceLipschitz(prim.shape) * r;
    const double bound =
        RemapDistance(NormalisedDistance(prim.shape, centre) - reach - kSlack, prim.core);
    if (bound < 1.0) e->candidates.push_back({&prim, box, bound});
  }
  std::sort(e->candidates.begin(), e->candidates.end(),
            [](const auto& x, const auto& y) { return x.bound < y.bound; });
  e->cell = cell;
  e->valid = true;
}

void WorldField::EvaluateGroup(const PointScratch::Entry& e, const glm::dvec3* lattice,
                               const uint32_t* points, size_t count, PointScratch* s) const {
  // EvaluatePoint's t over each point's voxel candidates (min does not depend on the
  // order); a candidate is skipped where its bound is at or above the point's t so far
  // (it cannot lower it) and where its bounds miss the point's voxel cube.
  // The group in structure-of-arrays form for LowerToShape: metres, voxel cube, t.
  std::array<std::vector<double>, 10>& g = s->group;
  for (std::vector<double>& a : g) a.resize(count);
  for (size_t k = 0; k < count; ++k) {
    const uint32_t i = points[k];
    const glm::dvec3 p = lattice[i] * voxel_size_;
    const Aabb box = VoxelBoxMetres(s->voxel[i], glm::ivec3(1), voxel_size_);
    g[0][k] = p.x;
    g[1][k] = p.y;
    g[2][k] = p.z;
    g[3][k] = box.lo.x;
    g[4][k] = box.lo.y;
    g[5][k] = box.lo.z;
    g[6][k] = box.hi.x;
    g[7][k] = box.hi.y;
    g[8][k] = box.hi.z;
    g[9][k] = 1.0;
  }
  const ShapePoints pts{g[0].data(), g[1].data(), g[2].data(), g[3].data(), g[4].data(),
                        g[5].data(), g[6].data(), g[7].data(), g[8].data()};
  for (const PointScratch::Candidate& c : e.candidates) {
    LowerToShape(c.prim->shape, c.prim->core, c.bound, c.box.lo, c.box.hi, pts, count, g[9].data());
  }
  for (size_t k = 0; k < count; ++k) {
    const uint32_t i = points[k];
    s->gt[i] = g[9][k];
    s->point_formations_begin[i] = static_cast<uint32_t>(s->formations.size());
    if (g[9][k] < 1.0) {
      const Aabb cube{{g[3][k], g[4][k], g[5][k]}, {g[6][k], g[7][k], g[8][k]}};
      for (const PointScratch::Formations& f : e.formations)
        if (f.box.Intersects(cube)) s->formations.push_back(f.field);
    }
    s->point_formations_end[i] = static_cast<uint32_t>(s->formations.size());
  }
}

void WorldField::IsStoneAtLattice(const glm::dvec3* lattice, size_t n, uint8_t* stone,
                                  PointScratch* s) const {
  static_assert(PointScratch::kEntries == 4096, "PointSlot gives 12 bits");
  if (s->owner != id_) {
    for (PointScratch::Entry& e : s->entries) e.valid = false;
    s->spare.valid = false;
    s->owner = id_;
  }
  for (auto* v : {&s->px, &s->py, &s->pz, &s->t}) v->clear();
  for (auto* v : {&s->index, &s->formations_begin, &s->formations_end}) v->clear();
  s->formations.clear();
  s->point_formations_begin.resize(n);
  s->point_formations_end.resize(n);
  const auto formation_holds = [&](const SpeleothemField* const* f, size_t count,
                                   const glm::dvec3& l) {
    // Fig. 5.4, as EvaluatePoint: in level-0 lattice units.
    for (size_t k = 0; k < count; ++k)
      if (f[k]->IsStone(l * level_scale_)) return true;
    return false;
  };
  // Pass 1: each point's voxel and cell entry (filled on a miss); points outside the
  // voxel range are stone at once.
  s->slot.resize(n);
  // group_size is all zeros between calls: only the slots used are reset at the end.
  s->used_slots.clear();
  s->voxel.resize(n);
  for (size_t i = 0; i < n; ++i) {
    glm::ivec3 voxel;
    if (!LatticeVoxel(lattice[i], &voxel)) {
      stone[i] = 1;
      s->slot[i] = PointScratch::kEntries;  // no group
      continue;
    }
    s->voxel[i] = voxel;
    // >> floors (C++20 shifts of negative ints are arithmetic).
    const glm::ivec3 cell(voxel.x >> PointScratch::kCellShift, voxel.y >> PointScratch::kCellShift,
                          voxel.z >> PointScratch::kCellShift);
    const size_t slot = PointSlot(cell);
    PointScratch::Entry& e = s->entries[slot];
    s->slot[i] = static_cast<uint16_t>(slot);
    if (s->group_size[slot]++ == 0) s->used_slots.push_back(static_cast<uint16_t>(slot));
    if (e.valid && e.cell == cell) continue;
    if (s->group_size[slot] > 1) {
      // Another cell of the same slot in this batch: its points keep the entry they
      // found; this point is grouped on its own (a collision, rare).
      --s->group_size[slot];
      s->slot[i] = PointScratch::kEntries + 1;
      continue;
    }
    FillPointEntry(cell, s, &e);
  }
  // Pass 2: the points grouped by entry (a counting sort), so that each candidate of a
  // cell is evaluated over all of the cell's points in one loop, its shape type resolved
  // once (std::visit outside the loop), as EvaluateVoxels does for a 2^3 block.
  s->order.clear();
  uint32_t grouped = 0;
  for (uint16_t k : s->used_slots) {
    s->group_begin[k] = s->group_fill[k] = grouped;
    grouped += s->group_size[k];
  }
  s->order.resize(grouped);
  for (size_t i = 0; i < n; ++i)
    if (s->slot[i] < PointScratch::kEntries)
      s->order[s->group_fill[s->slot[i]]++] = static_cast<uint32_t>(i);
  s->gt.resize(n);
  for (size_t i = 0; i < n; ++i) s->gt[i] = 1.0;
  for (uint16_t k : s->used_slots) {
    EvaluateGroup(s->entries[k], lattice, s->order.data() + s->group_begin[k], s->group_size[k], s);
    s->group_size[k] = 0;
  }
  for (size_t i = 0; i < n; ++i) {
    if (s->slot[i] != PointScratch::kEntries + 1) continue;
    // The collided ones, each with an entry of its own filled now.
    const glm::ivec3& voxel = s->voxel[i];
    const glm::ivec3 cell(voxel.x >> PointScratch::kCellShift, voxel.y >> PointScratch::kCellShift,
                          voxel.z >> PointScratch::kCellShift);
    if (!s->spare.valid || s->spare.cell != cell) FillPointEntry(cell, s, &s->spare);
    const uint32_t one = static_cast<uint32_t>(i);
    EvaluateGroup(s->spare, lattice, &one, 1, s);
  }
  // Pass 3: the rest of the rule per point, in order.
  for (size_t i = 0; i < n; ++i) {
    if (s->slot[i] == PointScratch::kEntries) continue;
    const double t = s->gt[i];
    const size_t formations_begin = s->point_formations_begin[i];
    const size_t formations_end = s->point_formations_end[i];
    if (t >= 1.0) {
      stone[i] = 1;
    } else if (t <= 0.0) {
      // Bias(0) = 0 is never above the noise (>= 0): only a formation can make it stone,
      // and no noise sample is needed (as in EvaluateVoxels).
      stone[i] = formation_holds(s->formations.data() + formations_begin,
                                 formations_end - formations_begin, lattice[i]);
    } else {
      const glm::dvec3 p = lattice[i] * voxel_size_;
      stone[i] = 0;
      s->px.push_back(p.x);
      s->py.push_back(p.y);
      s->pz.push_back(p.z);
      s->t.push_back(t);
      s->index.push_back(static_cast<uint32_t>(i));
      s->formations_begin.push_back(static_cast<uint32_t>(formations_begin));
      s->formations_end.push_back(static_cast<uint32_t>(formations_end));
    }
  }
  const size_t m = s->t.size();
  s->noise.resize(m);
  noise_batch_.Sample(s->px.data(), s->py.data(), s->pz.data(), m, s->noise.data());
  s->above.resize(m);
  BiasAboveBatch(s->t.data(), s->noise.data(), m, bias_exponent_, s->above.data());
  for (size_t k = 0; k < m; ++k) {
    const uint32_t i = s->index[k];
    stone[i] = s->above[k] != 0 ||
               formation_holds(s->formations.data() + s->formations_begin[k],
                               s->formations_end[k] - s->formations_begin[k], lattice[i]);
  }
}

}  // namespace cave
