// The distribution function of a whole world (thesis 3.1, Fig. 3.2; speleothems merged
// as in Fig. 5.4), evaluated per voxel and decided for whole blocks from bounds.
//
// Voxel v of the world lattice is the cube [v, v + 1) * voxel_size metres; its material
// is decided at its centre P = (v + 0.5) * voxel_size:
//   t = min over primitives of max(0, t_i(P) - core_i) / (1 - core_i), clamped to 1;
//   stone iff t >= 1, or bias(t, b) > noise(P), or a chamber's speleothems hold P.
//
// Classify() decides aligned blocks of 8^3, 4^3, 2^3 voxels from bounds before it looks
// at single voxels (DESIGN.md, Classify): t over a block lies within t(centre) +- L * r
// (L the shapes' Lipschitz bounds, r the distance from the block centre to its farthest
// voxel centre) and the noise within noise(centre) +- L_noise * r. A block of t >= 1 is
// stone without any noise sample; a block of t == 0 (a chamber's core) without
// speleothems is air without any noise sample; otherwise one noise sample at the block
// centre may settle it. The bounds are widened by 1e-9 so that rounding can never make
// a block decision differ from the per-voxel rule: Classify() and IsStone() agree bit
// for bit (tested).
//
// Thread safety: immutable; any number of threads may classify at once.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/noise/fractal_noise.h"
#include "common/octree/voxel_grid.h"
#include "common/world/world.h"

namespace cave {

struct ClassifyStats {
  uint64_t voxels = 0;  // voxels classified
  // Voxels whose classification was computed (not taken from a cache): summed over a
  // region's chunks and divided by their voxels, how often each voxel was classified.
  uint64_t classified_voxels = 0;
  uint64_t voxel_samples = 0;   // voxels evaluated one by one
  uint64_t noise_samples = 0;   // noise evaluations (voxels and block centres)
  uint64_t blocks_decided = 0;  // blocks settled from bounds
};

class WorldField {
 public:
  // Keeps a reference to `world`, which must outlive the field.
  explicit WorldField(const World& world);

  // The raw material (before cleanup) of one voxel; true for stone.
  bool IsStone(const glm::ivec3& voxel) const;

  // Classifies the voxel box [lo, lo + size) into *grid (resized to size; grid voxel
  // (0, 0, 0) is world voxel lo). Adds to *stats if given.
  void Classify(const glm::ivec3& lo, const glm::ivec3& size, VoxelGrid* grid,
                ClassifyStats* stats = nullptr) const;

  const World& world() const { return world_; }

 private:
  struct Candidates;
  bool EvaluateVoxel(const glm::ivec3& v, const std::vector<uint32_t>& candidates,
                     ClassifyStats* stats) const;
  void ClassifyBlock(const glm::ivec3& lo, int size, const std::vector<uint32_t>& candidates,
                     const glm::ivec3& grid_lo, VoxelGrid* grid, ClassifyStats* stats) const;
  double DistanceAt(const glm::dvec3& p, const std::vector<uint32_t>& candidates) const;

  const World& world_;
  FractalNoise noise_;
  double voxel_size_;
};

}  // namespace cave
