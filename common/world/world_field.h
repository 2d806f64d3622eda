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
// Classify() assembles its box from 32^3 bricks (brick_cache.h) that the field keeps in
// a shared cache, so a process classifies each brick about once however many chunk jobs
// ask for it. A brick is classified in one pass: its 8^3 blocks are decided or split
// from bounds, the voxels left are evaluated eight at a time per candidate primitive
// (shape_distance_batch.h: SIMD, the shape type resolved once per 2^3 block), and the
// noise of all the brick's undecided voxels is sampled in one batch (noise_batch.h) and
// compared with their bias in another (bias_batch.h), all with the scalar rule's bits.
//
// The implementation is in two files: world_field.cpp (voxels, bricks, levels) and
// world_field_points.cpp (the point rule, one point and batches).
//
// Thread safety: logically immutable; any number of threads may classify at once (the
// brick cache is internally synchronised).
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <glm/vec3.hpp>

#include "common/noise/fractal_noise.h"
#include "common/noise/noise_batch.h"
#include "common/octree/voxel_grid.h"
#include "common/world/brick_cache.h"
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
  // Default budget of the brick cache: 64 MiB hold 16384 mixed bricks, over 500 million
  // voxels, far more than the halo of any region in flight.
  static constexpr size_t kDefaultBrickCacheBytes = size_t{64} << 20;

  // Coarser levels exist up to this one (chunk_key.h's kMaxLevel says the same).
  static constexpr int kMaxLevel = 8;

  // The field of `level`: voxels 2^level times the spec's voxel size (a level-l voxel v
  // is the cube [v, v + 1) * voxel_size * 2^l, decided at its centre like every voxel,
  // DESIGN.md Levels of detail). Keeps a reference to `world`, which must outlive the
  // field. Precondition (asserted): 0 <= level <= kMaxLevel.
  explicit WorldField(const World& world, size_t brick_cache_bytes = kDefaultBrickCacheBytes,
                      int level = 0);
  ~WorldField();

  // The field of the same world at `level` (this one for level() == level), created on
  // first use and owned by this field, with a brick cache of a sixteenth of this one's
  // budget (coarse levels hold few bricks: a level has an eighth of the voxels of the
  // one below). Thread-safe; the reference lives as long as this field.
  // Precondition (asserted): level() <= level <= kMaxLevel, called on a level-0 field
  // or for its own level.
  const WorldField& AtLevel(int level) const;
  int level() const { return level_; }

  // The raw material (before cleanup) of one voxel; true for stone.
  bool IsStone(const glm::ivec3& voxel) const;

  // The raw material at an arbitrary point, given in this level's lattice units (world
  // metres = lattice * voxel_size()): the rule of a voxel centre applied at that point,
  // with the primitives near the voxel holding it (floor(lattice)). At a voxel centre,
  // lattice = v + 0.5, it is IsStone(v) bit for bit: the same expressions on the same
  // doubles. The speleothem fields see `lattice` as IsStone hands them a voxel centre.
  // Non-finite points and points outside the int32 voxel range are stone (the outside
  // of the world). Thread-safe.
  bool IsStoneAtLattice(const glm::dvec3& lattice) const;

  // IsStoneAtLattice over many points, for a caller that asks about thousands at once
  // (surface_projection.h): stone[i] = IsStoneAtLattice(lattice[i]) bit for bit, for i in
  // [0, n). The noise of the points it needs is taken in one call of the SIMD kernel
  // (noise_batch.h, the same bits as FractalNoise::Sample), the bias test through
  // bias_batch.h (BiasWith's decisions) and the shapes' distances through
  // shape_distance_batch.h (ShapeDistance's bits); the candidate primitives of an 8^3-voxel
  // cell come from a cache in *scratch, so the points of a cell look them up once.
  // `scratch` belongs to the caller (one per thread, reused from call to call, about
  // 300 KiB once grown); it remembers which field filled it (by the field's unique id, not
  // its address) and forgets its entries when another field uses it. Thread-safe (the
  // field); the arrays must not overlap.
  class PointScratch {
   private:
    friend class WorldField;
    // The primitives near a cell of 8^3 voxels (World::PrimitivesNear of the cell's
    // cube): a superset of every one of its voxels' candidates, from which a point takes
    // those whose bounds meet its voxel's cube, the very list IsStoneAtLattice(lattice)
    // looks up. t is their minimum, which does not depend on the order, and a primitive
    // can only lower it where its remapped distance is below the current minimum: each
    // keeps a lower bound of that distance over the whole cell (Lipschitz, as
    // ClassifyBlocks bounds a block), the list is sorted by it, and a point stops at the
    // first bound at or above its t. Primitives whose bound is 1 or more are left out
    // (they never lower t in the cell); formations are listed apart, since every voxel
    // candidate's formations are asked, whatever its distance.
    struct Candidate {
      const WorldPrimitive* prim;
      Aabb box;      // its bounds, as the primitive index holds them
      double bound;  // <= RemapDistance(distance) anywhere in the cell
    };
    struct Formations {
      Aabb box;  // the chamber's bounds
      const SpeleothemField* field;
    };
    struct Entry {
      bool valid = false;
      glm::ivec3 cell{0};
      std::vector<Candidate> candidates;  // ascending bound
      std::vector<Formations> formations;
    };
    static constexpr int kCellShift = 3;
    // Direct-mapped on the cell; 4096 entries hold the cells of a chunk's window (5^3 to
    // 7^3 of them, which every round of a projection sweeps) with few collisions.
    static constexpr size_t kEntries = 4096;
    uint64_t owner = 0;  // WorldField::id_ of the field the entries belong to; 0: none
    std::array<Entry, kEntries> entries;
    // Points whose t is in (0, 1), awaiting the noise: metres, t, index, and their
    // entries' formations (a range of `formations`).
    std::vector<double> px, py, pz, t, noise;
    std::vector<uint8_t> above;  // BiasWith(t) > noise
    std::vector<uint32_t> index, formations_begin, formations_end;
    std::vector<const SpeleothemField*> formations;
    std::vector<uint32_t> near;  // PrimitivesNear's answer on a miss
    // Per point of a call: its voxel, its entry (kEntries: outside the voxel range,
    // kEntries + 1: its cell collided with another in the call), its t, its formations
    // (a range of `formations`); the points in entry order; per group its metres, voxel
    // cube and t (`group`).
    std::vector<glm::ivec3> voxel;
    std::vector<uint16_t> slot;
    std::vector<double> gt;
    std::vector<uint32_t> point_formations_begin, point_formations_end, order;
    std::array<uint32_t, kEntries> group_size{}, group_begin{}, group_fill{};
    std::vector<uint16_t> used_slots;           // the entries of this call's groups
    std::array<std::vector<double>, 10> group;  // x, y, z, cube lo, cube hi, t
    Entry spare;                                // a collided point's entry
  };
  void IsStoneAtLattice(const glm::dvec3* lattice, size_t n, uint8_t* stone,
                        PointScratch* scratch) const;

  double voxel_size() const { return voxel_size_; }

  // Classifies the voxel box [lo, lo + size) into *grid (resized to size, storage
  // reused; grid voxel (0, 0, 0) is world voxel lo), from cached bricks where it can.
  // Adds to *stats if given (classified_voxels: the voxels of the bricks this call
  // computed).
  void Classify(const glm::ivec3& lo, const glm::ivec3& size, VoxelGrid* grid,
                ClassifyStats* stats = nullptr) const;

  // The raw brick at brick coordinates `key` (voxels [32 * key, 32 * key + 32)),
  // computed now, bypassing the cache. Adds to *stats.
  RawBrick ClassifyBrick(const glm::ivec3& key, ClassifyStats* stats) const;

  BrickCacheStats brick_cache_stats() const { return cache_->stats(); }
  const World& world() const { return world_; }

 private:
  struct BrickWork;
  bool EvaluateVoxel(const glm::ivec3& v, const std::vector<uint32_t>& candidates,
                     ClassifyStats* stats) const;
  // EvaluateVoxel's rule at lattice point `lattice` (metres lattice * voxel_size_);
  // counts noise samples in *stats if given.
  bool EvaluatePoint(const glm::dvec3& lattice, const std::vector<uint32_t>& candidates,
                     ClassifyStats* stats) const;
  // The batch IsStoneAtLattice's steps: an entry for `cell`, and t (with the formations
  // to ask) for `count` points of one entry (indices into lattice).
  void FillPointEntry(const glm::ivec3& cell, PointScratch* s, PointScratch::Entry* e) const;
  void EvaluateGroup(const PointScratch::Entry& e, const glm::dvec3* lattice,
                     const uint32_t* points, size_t count, PointScratch* s) const;
  void ClassifyBlocks(BrickWork* work) const;
  void EvaluateVoxels(const glm::ivec3& lo, size_t cand_begin, size_t cand_end,
                      BrickWork* work) const;
  void ResolvePending(BrickWork* work) const;
  // ClassifyBrick on a work already Reset to the brick.
  RawBrick ClassifyBrickWith(BrickWork* work) const;

  const World& world_;
  // Unique per field ever made in the process (from 1), so a PointScratch can tell a new
  // field made where an old one was from the old one.
  const uint64_t id_;
  int level_;
  size_t brick_cache_bytes_;
  FractalNoise noise_;
  NoiseBatch noise_batch_;  // noise_ over arrays of points, bit for bit (noise_batch.h)
  double voxel_size_;
  // Speleothem fields work in level-0 lattice units: a level-l lattice point times 2^l
  // (exact), so a coarse voxel sees the formations at its centre.
  double level_scale_;
  double bias_exponent_;  // BiasExponent(spec.bias), computed once
  std::unique_ptr<BrickCache> cache_;
  // The coarser levels' fields (AtLevel), each made once.
  mutable std::array<std::once_flag, kMaxLevel + 1> level_once_;
  mutable std::array<std::unique_ptr<WorldField>, kMaxLevel + 1> levels_;
};

}  // namespace cave
