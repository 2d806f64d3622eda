#include "common/world/world_field.h"

#include <algorithm>
#include <cmath>

#include "common/distribution/bias.h"
#include "common/speleothem/speleothem_field.h"

namespace cave {
namespace {

// Widening of every bound, far above the rounding error of the expressions involved
// (relative 1e-16 on values of order 1..1e4) and far below any decision that matters.
constexpr double kSlack = 1e-9;

double Remap(double t, double core) {
  return std::max(0.0, t - core) / (1.0 - core);
}

Aabb VoxelBoxMetres(const glm::ivec3& lo, const glm::ivec3& size, double voxel_size) {
  return {glm::dvec3(lo) * voxel_size, glm::dvec3(lo + size) * voxel_size};
}

}  // namespace

WorldField::WorldField(const World& world)
    : world_(world),
      noise_(NoiseParams{world.spec().noise.kind, world.spec().seed, world.spec().noise.frequency,
                         world.spec().noise.octaves}),
      voxel_size_(world.spec().voxel_size) {}

double WorldField::DistanceAt(const glm::dvec3& p, const std::vector<uint32_t>& candidates) const {
  double t = 1.0;
  for (uint32_t i : candidates) {
    const WorldPrimitive& prim = world_.primitives()[i];
    t = std::min(t, Remap(NormalisedDistance(prim.shape, p), prim.core));
  }
  return t;
}

bool WorldField::EvaluateVoxel(const glm::ivec3& v, const std::vector<uint32_t>& candidates,
                               ClassifyStats* stats) const {
  ++stats->voxel_samples;
  const glm::dvec3 p = (glm::dvec3(v) + 0.5) * voxel_size_;
  const double t = DistanceAt(p, candidates);
  if (t >= 1.0) return true;
  ++stats->noise_samples;
  if (Bias(t, world_.spec().bias) > noise_.Sample(p)) return true;
  // Fig. 5.4: air by the original rule may still belong to a formation. Fields work in
  // voxel-lattice units.
  const glm::dvec3 lattice = glm::dvec3(v) + 0.5;
  for (uint32_t i : candidates) {
    const SpeleothemField* f = world_.Speleothems(i);
    if (f != nullptr && f->IsStone(lattice)) return true;
  }
  return false;
}

bool WorldField::IsStone(const glm::ivec3& voxel) const {
  std::vector<uint32_t> candidates;
  world_.PrimitivesNear(VoxelBoxMetres(voxel, glm::ivec3(1), voxel_size_), &candidates);
  ClassifyStats unused;
  return EvaluateVoxel(voxel, candidates, &unused);
}

void WorldField::ClassifyBlock(const glm::ivec3& lo, int size,
                               const std::vector<uint32_t>& candidates, const glm::ivec3& grid_lo,
                               VoxelGrid* grid, ClassifyStats* stats) const {
  const glm::ivec3 g = lo - grid_lo;
  if (size == 1) {
    if (grid->InBounds(g.x, g.y, g.z))
      grid->Set(g.x, g.y, g.z, EvaluateVoxel(lo, candidates, stats));
    return;
  }
  // Only the primitives whose bounds meet this block can bring t below 1 in it.
  const Aabb box = VoxelBoxMetres(lo, glm::ivec3(size), voxel_size_);
  std::vector<uint32_t> near;
  for (uint32_t i : candidates) {
    glm::dvec3 plo, phi;
    ShapeBounds(world_.primitives()[i].shape, &plo, &phi);
    if (box.Intersects(Aabb{plo, phi})) near.push_back(i);
  }
  auto fill = [&](bool stone) {
    ++stats->blocks_decided;
    for (int z = 0; z < size; ++z)
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          if (grid->InBounds(g.x + x, g.y + y, g.z + z))
            grid->Set(g.x + x, g.y + y, g.z + z, stone);
        }
  };
  if (near.empty()) return fill(true);
  // Bounds of t over the block's voxel centres: within r of the block's centre.
  const glm::dvec3 centre = (glm::dvec3(lo) + 0.5 * size) * voxel_size_;
  const double r = 0.5 * (size - 1) * voxel_size_ * std::sqrt(3.0) * (1.0 + kSlack);
  double t_lo = 1.0, t_hi = 1.0;
  for (uint32_t i : near) {
    const WorldPrimitive& prim = world_.primitives()[i];
    const double t = NormalisedDistance(prim.shape, centre);
    const double reach = NormalisedDistanceLipschitz(prim.shape) * r;
    t_lo = std::min(t_lo, Remap(t - reach - kSlack, prim.core));
    t_hi = std::min(t_hi, Remap(t + reach + kSlack, prim.core));
  }
  if (t_lo >= 1.0) return fill(true);  // outside every primitive: rock, no noise
  bool formations = false;
  for (uint32_t i : near) {
    const SpeleothemField* f = world_.Speleothems(i);
    formations = formations ||
                 (f != nullptr &&
                  f->AnyFormation(glm::ivec2(lo.x, lo.z), glm::ivec2(lo.x + size, lo.z + size)));
  }
  if (t_hi <= 0.0 && !formations) return fill(false);  // a chamber's core: air, no noise
  // One noise sample at the centre bounds the noise over the block.
  ++stats->noise_samples;
  const double n = noise_.Sample(centre);
  const double spread = noise_.Lipschitz() * r + kSlack;
  const double b = world_.spec().bias;
  if (Bias(std::max(t_lo, 0.0), b) - kSlack > n + spread) return fill(true);
  if (!formations && Bias(std::min(t_hi, 1.0), b) + kSlack < n - spread) return fill(false);
  const int half = size / 2;
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 o(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    ClassifyBlock(lo + o * half, half, near, grid_lo, grid, stats);
  }
}

void WorldField::Classify(const glm::ivec3& lo, const glm::ivec3& size, VoxelGrid* grid,
                          ClassifyStats* stats) const {
  ClassifyStats local;
  *grid = VoxelGrid(size.x, size.y, size.z, true);
  local.voxels = static_cast<uint64_t>(size.x) * size.y * size.z;
  local.classified_voxels = local.voxels;
  std::vector<uint32_t> candidates;
  world_.PrimitivesNear(VoxelBoxMetres(lo, size, voxel_size_), &candidates);
  // Aligned blocks of kBlock^3 cover the box; each is decided or split.
  constexpr int kBlock = 8;
  auto align_down = [](int v) {
    return v >= 0 ? v / kBlock * kBlock : -((-v + kBlock - 1) / kBlock) * kBlock;
  };
  const glm::ivec3 first(align_down(lo.x), align_down(lo.y), align_down(lo.z));
  const glm::ivec3 end = lo + size;
  for (int z = first.z; z < end.z; z += kBlock)
    for (int y = first.y; y < end.y; y += kBlock)
      for (int x = first.x; x < end.x; x += kBlock) {
        ClassifyBlock(glm::ivec3(x, y, z), kBlock, candidates, lo, grid, &local);
      }
  if (stats != nullptr) {
    stats->voxels += local.voxels;
    stats->classified_voxels += local.classified_voxels;
    stats->voxel_samples += local.voxel_samples;
    stats->noise_samples += local.noise_samples;
    stats->blocks_decided += local.blocks_decided;
  }
}

}  // namespace cave
