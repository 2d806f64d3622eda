#include "common/world/world_field.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "common/distribution/bias.h"
#include "common/distribution/bias_batch.h"
#include "common/distribution/shape_distance.h"
#include "common/distribution/shape_distance_batch.h"
#include "common/speleothem/speleothem_field.h"
#include "common/world/voxel_box.h"

namespace cave {
namespace {

constexpr int kBrick = RawBrick::kSize;
// Blocks of kBlock^3 tile a brick; each is decided from bounds or split (8, 4, 2, 1).
constexpr int kBlock = 8;

// ORs the 32 bits of `bits` (bit i = voxel x0 + i) into a padded grid row of nx voxels
// whose bit 0 is voxel 0; bits outside [0, nx) are dropped by the caller's final mask,
// those below 0 here.
void OrBits(uint64_t* row, int words, int x0, uint32_t bits) {
  uint64_t v = bits;
  if (x0 < 0) {
    v >>= -x0;
    x0 = 0;
  }
  const int w = x0 >> 6, shift = x0 & 63;
  if (w >= words) return;
  row[w] |= v << shift;
  if (shift > 32 && w + 1 < words) row[w + 1] |= v >> (64 - shift);
}

uint64_t NextFieldId() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

// A candidate primitive of one brick, with what the block tests need resolved once.
struct BrickCandidate {
  uint32_t index;  // into World::primitives()
  const WorldPrimitive* prim;
  Aabb box;
  double lipschitz;
};

// The state of one brick's classification.
struct WorldField::BrickWork {
  glm::ivec3 lo{0};  // world voxel of brick voxel (0, 0, 0)
  std::array<uint32_t, RawBrick::kRows>* rows = nullptr;
  ClassifyStats* stats = nullptr;
  std::vector<BrickCandidate> candidates;
  // Candidate lists (indices into `candidates`): the brick's, then each block's own,
  // appended as its level is classified (a brick's blocks hold a few thousand entries).
  std::vector<uint32_t> lists;
  // Voxels left for the noise (structure of arrays, for a batch noise call): centre in
  // metres, t, brick-local voxel, and the 2^3 block's candidate list for the speleothem
  // test (a range of pending_lists).
  std::vector<double> px, py, pz, t, noise;
  std::vector<glm::ivec3> voxel;
  std::vector<uint32_t> list_begin, list_end;
  std::vector<uint32_t> pending_lists;
  std::vector<uint8_t> above;  // per voxel left: BiasWith(t) > noise
  std::vector<uint32_t> near;  // the brick's primitives (World::PrimitivesNear)
  // ClassifyBlocks: the blocks of a level and of the next, each with the range of
  // `lists` to filter its candidates from; the blocks waiting for their centre's noise
  // (with their own candidates, t bounds and formations flag) and those centres.
  struct Block {
    glm::ivec3 lo;
    uint32_t begin, end;
  };
  struct Waiting {
    glm::ivec3 lo;
    uint32_t begin, end;
    double t_lo, t_hi;
    bool formations;
  };
  std::vector<Block> blocks, next_blocks;
  std::vector<Waiting> waiting;
  std::vector<double> cx, cy, cz, cnoise;

  // Empties every list, keeping the storage (a thread reuses one work from brick to
  // brick: growing a dozen vectors afresh per brick was a visible share of Classify).
  void Reset(const glm::ivec3& brick_lo, ClassifyStats* brick_stats) {
    lo = brick_lo;
    rows = nullptr;
    stats = brick_stats;
    for (auto* v : {&px, &py, &pz, &t, &noise}) v->clear();
    for (auto* v : {&lists, &list_begin, &list_end, &pending_lists, &near}) v->clear();
    candidates.clear();
    voxel.clear();
  }

  void Set(const glm::ivec3& world_voxel) {
    const glm::ivec3 l = world_voxel - lo;
    (*rows)[l.y + kBrick * l.z] |= 1u << l.x;
  }
  void Fill(const glm::ivec3& block_lo, int size) {
    const glm::ivec3 l = block_lo - lo;
    const uint32_t mask = ((1u << size) - 1) << l.x;  // size <= kBlock
    for (int z = l.z; z < l.z + size; ++z)
      for (int y = l.y; y < l.y + size; ++y) (*rows)[y + kBrick * z] |= mask;
  }
};

WorldField::WorldField(const World& world, size_t brick_cache_bytes, int level)
    : world_(world),
      id_(NextFieldId()),
      level_(level),
      brick_cache_bytes_(brick_cache_bytes),
      // The noise's own seed (World::Build resolved an unset one to the world seed);
      // generator 2 read the world seed here, ignoring a spec's noise.seed.
      noise_(NoiseParams{world.spec().noise.kind,
                         world.spec().noise.seed.value_or(world.spec().seed),
                         world.spec().noise.frequency, world.spec().noise.octaves}),
      noise_batch_(noise_),
      // A power of two times the spec's size: exact, so every level's voxel centres are
      // the same doubles whichever way they are computed.
      voxel_size_(std::ldexp(world.spec().voxel_size, level)),
      level_scale_(std::ldexp(1.0, level)),
      bias_exponent_(BiasExponent(world.spec().bias)),
      cache_(std::make_unique<BrickCache>(brick_cache_bytes)) {}

WorldField::~WorldField() = default;

const WorldField& WorldField::AtLevel(int level) const {
  if (level == level_) return *this;
  assert(level_ == 0 && level > 0 && level <= kMaxLevel);
  std::call_once(level_once_[level], [&] {
    levels_[level] = std::make_unique<WorldField>(world_, brick_cache_bytes_ / 16, level);
  });
  return *levels_[level];
}

bool WorldField::EvaluateVoxel(const glm::ivec3& v, const std::vector<uint32_t>& candidates,
                               ClassifyStats* stats) const {
  ++stats->voxel_samples;
  return EvaluatePoint(glm::dvec3(v) + 0.5, candidates, stats);
}

bool WorldField::EvaluatePoint(const glm::dvec3& lattice, const std::vector<uint32_t>& candidates,
                               ClassifyStats* stats) const {
  const glm::dvec3 p = lattice * voxel_size_;
  double t = 1.0;
  for (uint32_t i : candidates) {
    const WorldPrimitive& prim = world_.primitives()[i];
    t = std::min(t, RemapDistance(NormalisedDistance(prim.shape, p), prim.core));
  }
  if (t >= 1.0) return true;
  if (stats != nullptr) ++stats->noise_samples;
  if (Bias(t, world_.spec().bias) > noise_.Sample(p)) return true;
  // Fig. 5.4: air by the original rule may still belong to a formation. Fields work in
  // level-0 voxel-lattice units.
  for (uint32_t i : candidates) {
    const SpeleothemField* f = world_.Speleothems(i);
    if (f != nullptr && f->IsStone(lattice * level_scale_)) return true;
  }
  return false;
}

bool WorldField::IsStone(const glm::ivec3& voxel) const {
  std::vector<uint32_t> candidates;
  world_.PrimitivesNear(VoxelBoxMetres(voxel, glm::ivec3(1), voxel_size_), &candidates);
  ClassifyStats unused;
  return EvaluateVoxel(voxel, candidates, &unused);
}

void WorldField::EvaluateVoxels(const glm::ivec3& lo, size_t cand_begin, size_t cand_end,
                                BrickWork* work) const {
  // The 2^3 voxels of the block at lo, as IsStone decides each: t from every candidate
  // of the block (the shape type resolved once per candidate), then the noise later.
  glm::dvec3 p[8];
  double px[8], py[8], pz[8], t[8];
  for (int k = 0; k < 8; ++k) {
    const glm::ivec3 v = lo + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    p[k] = (glm::dvec3(v) + 0.5) * voxel_size_;
    px[k] = p[k].x;
    py[k] = p[k].y;
    pz[k] = p[k].z;
    t[k] = 1.0;
  }
  // Every candidate counts for every voxel of the block: no bound, an unbounded box (the
  // points' own coordinates stand in for their cubes).
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const ShapePoints pts{px, py, pz, px, py, pz, px, py, pz};
  for (size_t c = cand_begin; c < cand_end; ++c) {
    const WorldPrimitive& prim = *work->candidates[work->lists[c]].prim;
    LowerToShape(prim.shape, prim.core, -kInf, glm::dvec3(-kInf), glm::dvec3(kInf), pts, 8, t);
  }
  work->stats->voxel_samples += 8;
  bool listed = false;
  for (int k = 0; k < 8; ++k) {
    const glm::ivec3 v = lo + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    if (t[k] >= 1.0) {
      work->Set(v);
      continue;
    }
    if (t[k] <= 0.0) {
      // A core voxel: Bias(0) = 0 is never above the noise (>= 0), so only a formation
      // can make it stone; no noise sample.
      const glm::dvec3 lattice = glm::dvec3(v) + 0.5;
      for (size_t c = cand_begin; c < cand_end; ++c) {
        const SpeleothemField* f = world_.Speleothems(work->candidates[work->lists[c]].index);
        if (f != nullptr && f->IsStone(lattice * level_scale_)) {
          work->Set(v);
          break;
        }
      }
      continue;
    }
    if (!listed) {
      listed = true;
      work->list_begin.push_back(static_cast<uint32_t>(work->pending_lists.size()));
      for (size_t c = cand_begin; c < cand_end; ++c)
        work->pending_lists.push_back(work->candidates[work->lists[c]].index);
      work->list_end.push_back(static_cast<uint32_t>(work->pending_lists.size()));
    } else {
      work->list_begin.push_back(work->list_begin.back());
      work->list_end.push_back(work->list_end.back());
    }
    work->px.push_back(p[k].x);
    work->py.push_back(p[k].y);
    work->pz.push_back(p[k].z);
    work->t.push_back(t[k]);
    work->voxel.push_back(v);
  }
}

void WorldField::ClassifyBlocks(BrickWork* work) const {
  // The brick's 8^3 blocks, then the 4^3 and 2^3 blocks of those the bounds leave
  // undecided, level by level (thesis 3.1's rule decided for whole blocks from bounds,
  // DESIGN.md Classify). Each block is decided as the recursive version decided it, with
  // the same expressions; level by level lets the noise samples at the centres of a
  // level's blocks be taken in one call of the SIMD kernel (noise_batch.h: the bits of
  // noise_.Sample), where the recursion took them one at a time. Only the order in which
  // blocks set their bits changes, and bits are ORed.
  ClassifyStats* stats = work->stats;
  std::vector<BrickWork::Block>& blocks = work->blocks;
  std::vector<BrickWork::Block>& next = work->next_blocks;
  std::vector<BrickWork::Waiting>& waiting = work->waiting;
  blocks.clear();
  const uint32_t all = static_cast<uint32_t>(work->lists.size());
  for (int z = 0; z < kBrick; z += kBlock)
    for (int y = 0; y < kBrick; y += kBlock)
      for (int x = 0; x < kBrick; x += kBlock)
        blocks.push_back({work->lo + glm::ivec3(x, y, z), 0, all});
  const auto split = [&](const glm::ivec3& lo, int size, uint32_t begin, uint32_t end) {
    const int half = size / 2;
    if (half == 1) {
      EvaluateVoxels(lo, begin, end, work);
      return;
    }
    for (int c = 0; c < 8; ++c) {
      const glm::ivec3 o(c & 1, (c >> 1) & 1, (c >> 2) & 1);
      next.push_back({lo + o * half, begin, end});
    }
  };
  const auto fill = [&](const glm::ivec3& lo, int size, bool stone) {
    ++stats->blocks_decided;
    if (stone) work->Fill(lo, size);
  };
  for (int size = kBlock; size >= 2; size /= 2) {
    next.clear();
    waiting.clear();
    for (auto* v : {&work->cx, &work->cy, &work->cz}) v->clear();
    const double r = 0.5 * (size - 1) * voxel_size_ * std::sqrt(3.0) * (1.0 + kSlack);
    for (const BrickWork::Block& block : blocks) {
      const glm::ivec3 lo = block.lo;
      // Only the primitives whose bounds meet this block can bring t below 1 in it.
      const Aabb box = VoxelBoxMetres(lo, glm::ivec3(size), voxel_size_);
      const uint32_t begin = static_cast<uint32_t>(work->lists.size());
      for (uint32_t c = block.begin; c < block.end; ++c) {
        const uint32_t k = work->lists[c];
        if (box.Intersects(work->candidates[k].box)) work->lists.push_back(k);
      }
      const uint32_t end = static_cast<uint32_t>(work->lists.size());
      if (begin == end) {
        fill(lo, size, true);
        continue;
      }
      // Bounds of t over the block's voxel centres: within r of the block's centre.
      const glm::dvec3 centre = (glm::dvec3(lo) + 0.5 * size) * voxel_size_;
      double t_lo = 1.0, t_hi = 1.0;
      for (uint32_t c = begin; c < end; ++c) {
        const BrickCandidate& cand = work->candidates[work->lists[c]];
        const double t = NormalisedDistance(cand.prim->shape, centre);
        const double reach = cand.lipschitz * r;
        t_lo = std::min(t_lo, RemapDistance(t - reach - kSlack, cand.prim->core));
        t_hi = std::min(t_hi, RemapDistance(t + reach + kSlack, cand.prim->core));
      }
      if (t_lo >= 1.0) {  // outside every primitive: rock, no noise
        fill(lo, size, true);
        continue;
      }
      bool formations = false;
      for (uint32_t c = begin; c < end; ++c) {
        const SpeleothemField* f = world_.Speleothems(work->candidates[work->lists[c]].index);
        formations =
            formations ||
            (f != nullptr && f->AnyFormation(glm::ivec2(lo.x, lo.z) * (1 << level_),
                                             glm::ivec2(lo.x + size, lo.z + size) * (1 << level_)));
      }
      if (t_hi <= 0.0 && !formations) {  // a chamber's core: air, no noise
        fill(lo, size, false);
        continue;
      }
      // In a core with formations (t_hi <= 0) no noise can decide the block: Bias(0) = 0
      // is never above the noise, and air needs no formations. Split it without a sample.
      if (!(t_hi > 0.0)) {
        split(lo, size, begin, end);
        continue;
      }
      // One noise sample at the centre bounds the noise over the block: taken below,
      // with the level's other centres.
      waiting.push_back({lo, begin, end, t_lo, t_hi, formations});
      work->cx.push_back(centre.x);
      work->cy.push_back(centre.y);
      work->cz.push_back(centre.z);
    }
    const size_t m = waiting.size();
    stats->noise_samples += m;
    work->cnoise.resize(m);
    noise_batch_.Sample(work->cx.data(), work->cy.data(), work->cz.data(), m, work->cnoise.data());
    const double spread = noise_.Lipschitz() * r + kSlack;
    for (size_t i = 0; i < m; ++i) {
      const BrickWork::Waiting& w = waiting[i];
      const double n = work->cnoise[i];
      if (BiasWith(std::max(w.t_lo, 0.0), bias_exponent_) - kSlack > n + spread) {
        fill(w.lo, size, true);
      } else if (!w.formations &&
                 BiasWith(std::min(w.t_hi, 1.0), bias_exponent_) + kSlack < n - spread) {
        fill(w.lo, size, false);
      } else {
        split(w.lo, size, w.begin, w.end);
      }
    }
    blocks.swap(next);
  }
  assert(blocks.empty());  // 2^3 blocks went to EvaluateVoxels
}

void WorldField::ResolvePending(BrickWork* work) const {
  const size_t n = work->t.size();
  work->stats->noise_samples += n;
  // One SIMD kernel call over every undecided voxel of the brick: the same bits as
  // noise_.Sample point by point (noise_batch.h), so the chunk bytes do not change.
  work->noise.resize(n);
  noise_batch_.Sample(work->px.data(), work->py.data(), work->pz.data(), n, work->noise.data());
  // BiasWith(t, e) > noise for all of them, with SIMD, the same decisions (bias_batch.h).
  work->above.resize(n);
  BiasAboveBatch(work->t.data(), work->noise.data(), n, bias_exponent_, work->above.data());
  for (size_t i = 0; i < n; ++i) {
    bool stone = work->above[i] != 0;
    // Fig. 5.4: air by the original rule may still belong to a formation. Fields work
    // in voxel-lattice units.
    const glm::dvec3 lattice = glm::dvec3(work->voxel[i]) + 0.5;
    for (uint32_t k = work->list_begin[i]; !stone && k < work->list_end[i]; ++k) {
      const SpeleothemField* f = world_.Speleothems(work->pending_lists[k]);
      stone = f != nullptr && f->IsStone(lattice * level_scale_);
    }
    if (stone) work->Set(work->voxel[i]);
  }
}

RawBrick WorldField::ClassifyBrick(const glm::ivec3& key, ClassifyStats* stats) const {
  // This thread's spare work, taken for the call and put back after it (a nested call,
  // if there ever were one, would find none and make its own).
  thread_local std::unique_ptr<BrickWork> spare;
  std::unique_ptr<BrickWork> taken =
      spare != nullptr ? std::move(spare) : std::make_unique<BrickWork>();
  BrickWork& work = *taken;
  work.Reset(key * kBrick, stats);
  RawBrick brick = ClassifyBrickWith(&work);
  spare = std::move(taken);
  return brick;
}

RawBrick WorldField::ClassifyBrickWith(BrickWork* work_ptr) const {
  BrickWork& work = *work_ptr;
  ClassifyStats* stats = work.stats;
  RawBrick brick;
  std::vector<uint32_t>& near = work.near;
  world_.PrimitivesNear(VoxelBoxMetres(work.lo, glm::ivec3(kBrick), voxel_size_), &near);
  stats->classified_voxels += uint64_t{kBrick} * kBrick * kBrick;
  if (near.empty()) {
    stats->blocks_decided += (kBrick / kBlock) * (kBrick / kBlock) * (kBrick / kBlock);
    brick.kind = RawBrick::Kind::kAllStone;
    return brick;
  }
  for (uint32_t i : near) {
    const WorldPrimitive& prim = world_.primitives()[i];
    BrickCandidate c{i, &prim, {}, NormalisedDistanceLipschitz(prim.shape)};
    ShapeBounds(prim.shape, &c.box.lo, &c.box.hi);
    work.candidates.push_back(c);
    work.lists.push_back(static_cast<uint32_t>(work.lists.size()));
  }
  brick.rows = std::make_unique<std::array<uint32_t, RawBrick::kRows>>();
  brick.rows->fill(0);
  work.rows = brick.rows.get();
  ClassifyBlocks(&work);
  ResolvePending(&work);
  brick.Compact();
  return brick;
}

void WorldField::Classify(const glm::ivec3& lo, const glm::ivec3& size, VoxelGrid* grid,
                          ClassifyStats* stats) const {
  ClassifyStats local;
  grid->Assign(size.x, size.y, size.z, false);
  local.voxels = static_cast<uint64_t>(size.x) * size.y * size.z;
  // The bricks meeting the box (>> floors: C++20 shifts of negative ints are arithmetic).
  const glm::ivec3 b0(lo.x >> 5, lo.y >> 5, lo.z >> 5);
  const glm::ivec3 hi = lo + size - 1;
  const glm::ivec3 nb = glm::ivec3(hi.x >> 5, hi.y >> 5, hi.z >> 5) - b0 + 1;
  static_assert(kBrick == 32, "the shifts above assume 32-voxel bricks");
  std::vector<std::shared_ptr<const RawBrick>> bricks(static_cast<size_t>(nb.x) * nb.y * nb.z);
  const BrickCache::Compute compute = [&](const glm::ivec3& key) {
    return ClassifyBrick(key, &local);
  };
  // First the bricks nobody else is computing (taking or computing them), then, waiting,
  // the ones another thread was computing.
  for (bool wait : {false, true})
    for (int z = 0; z < nb.z; ++z)
      for (int y = 0; y < nb.y; ++y)
        for (int x = 0; x < nb.x; ++x) {
          std::shared_ptr<const RawBrick>& b = bricks[x + nb.x * (y + nb.y * z)];
          bool computed = false;
          if (b == nullptr) b = cache_->Get(b0 + glm::ivec3(x, y, z), compute, wait, &computed);
        }
  const int words = grid->words_per_row();
  const uint64_t last_mask = size.x % 64 == 0 ? ~uint64_t{0} : (uint64_t{1} << (size.x % 64)) - 1;
  for (int z = 0; z < size.z; ++z) {
    const int wz = lo.z + z, bz = (wz >> 5) - b0.z, lz = wz & 31;
    for (int y = 0; y < size.y; ++y) {
      const int wy = lo.y + y, by = (wy >> 5) - b0.y, ly = wy & 31;
      uint64_t* row = grid->MutableRow(y, z);
      for (int bx = 0; bx < nb.x; ++bx) {
        const uint32_t bits = bricks[bx + nb.x * (by + nb.y * bz)]->Row(ly, lz);
        if (bits != 0) OrBits(row, words, (b0.x + bx) * kBrick - lo.x, bits);
      }
      row[words - 1] &= last_mask;
    }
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
