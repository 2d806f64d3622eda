#include "common/chunk/chunk_pipeline.h"

#include <time.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <chrono>
#include <cmath>

#include "common/chunk/chunk_encoding.h"
#include "common/chunk/chunk_faces.h"
#include "common/chunk/coarse_band.h"
#include "common/chunk/surface_projection.h"
#include "common/surface/boundary_mesh.h"
#include "common/surface/laplacian_smoothing.h"
#include "common/surface/occupancy.h"
#include "common/surface/vertex_normals.h"

namespace cave {
namespace {

// Wall and thread CPU time since construction or the last Lap().
class PhaseClock {
 public:
  PhaseClock() { Lap(nullptr, nullptr); }
  void Lap(double* wall, double* cpu) {
    const auto w = std::chrono::steady_clock::now();
    const double c = ThreadCpuSeconds();
    if (wall != nullptr) *wall += std::chrono::duration<double>(w - wall_).count();
    if (cpu != nullptr) *cpu += c - cpu_;
    wall_ = w;
    cpu_ = c;
  }

 private:
  static double ThreadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  std::chrono::steady_clock::time_point wall_;
  double cpu_ = 0;
};

}  // namespace

PhaseSeconds& PhaseSeconds::operator+=(const PhaseSeconds& o) {
  classify += o.classify;
  cleanup += o.cleanup;
  octree += o.octree;
  mesh += o.mesh;
  smooth += o.smooth;
  encode += o.encode;
  return *this;
}

void ChunkPipeline::Bind(const WorldField& field) {
  field_ = &field;
  size_ = field.world().spec().chunk_size;
  margin_ = field.world().spec().smooth_iterations + 2;
  band_width_ = CoarseBandWidth(field.world().spec());
  projection_ = field.world().spec().surface_projection;
  halo_ = field.world().spec().cleanup_extent;
}

void ChunkPipeline::Classify(const ChunkKey& key, uint32_t coarser_mask) {
  assert(key.level >= 0 && key.level <= kMaxLevel && (coarser_mask == 0 || key.level < kMaxLevel));
  key_ = key;
  mask_ = coarser_mask & kAllNeighbours;
  result_ = GeneratedChunk{};
  result_.mesh.key = key;
  result_.mesh.chunk_size = size_;
  result_.coarser_mask = mask_;
  own_faces_ = 0;
  chunk_lo_ = key.Origin(size_);
  reach_ = margin_ + 1 + 2 * halo_;
  // Next to a coarser chunk the margin reaches 2M into the band (chunk_faces.h), and the
  // window starts on the coarser lattice (coarse_band.h).
  if (mask_ != 0) reach_ = (std::max(reach_, 2 * band_width_ + 2) + 1) & ~1;
  origin_ = chunk_lo_ - reach_;
  field_->AtLevel(key.level).Classify(origin_, glm::ivec3(size_ + 2 * reach_), &window_,
                                      &result_.stats.classify);
}

void ChunkPipeline::Cleanup() {
  const int reach = reach_;
  const glm::ivec3 size(size_ + 2 * reach), chunk_lo(reach), chunk_size(size_);
  ChunkStats& st = result_.stats;
  // A chunk whose own raw voxels are all stone, with S >= H, keeps them all: they form
  // one stone component spanning S >= H (not small), and the air pass turns nothing
  // into air. It has no air voxel, hence no face, so nothing else of the window matters
  // (unless a coarse band brings air: then the rest is needed).
  if (size_ >= halo_ && mask_ == 0) {
    bool all_stone = true;
    for (int z = reach; z < reach + size_ && all_stone; ++z)
      for (int y = reach; y < reach + size_ && all_stone; ++y) {
        const uint64_t* first = window_.Row(y, z);
        for (int x = reach; x < reach + size_ && all_stone; x += 64) {
          const int n = std::min(64, reach + size_ - x);
          const int w = x >> 6, shift = x & 63;
          uint64_t bits = first[w] >> shift;
          if (shift != 0 && shift + n > 64) bits |= first[w + 1] << (64 - shift);
          const uint64_t mask = n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
          all_stone = (bits & mask) == mask;
        }
      }
    if (all_stone) return;
  }
  // Stone components over the whole window: right for the window shrunk by H.
  FlipSmallComponents(&window_, true, halo_, glm::ivec3(0), size, chunk_lo, chunk_size,
                      &st.stone_pass);
  // Air components over that shrunk window: right for the window shrunk by 2H, which
  // is the chunk grown by M + 1.
  FlipSmallComponents(&window_, false, halo_, glm::ivec3(halo_), size - 2 * halo_, chunk_lo,
                      chunk_size, &st.air_pass);
  if (mask_ != 0) {
    ApplyCoarseBand(*field_, key_, mask_, size_, band_width_, halo_, origin_, &window_, &band_,
                    &band_scratch_, &st.classify);
  }
}

void ChunkPipeline::OctreeAndFaces() {
  // Steps 3-4: the faces the chunk's octree and air flood fill would give, computed
  // from the final classification directly (chunk_faces.h).
  ChunkOwnFaces(window_, origin_, chunk_lo_, size_, deep() ? 2 * band_width_ : margin_,
                &face_scratch_, &faces_, band());
  own_faces_ = faces_.size();
  result_.stats.faces = own_faces_;
}

void ChunkPipeline::Mesh() {
  const Occupancy occ{&window_, origin_, band()};
  // Next to a coarser chunk the shell counts the band's width W in coarse voxels (2W).
  AddMarginFaces(window_, origin_, chunk_lo_, size_, mask_ != 0 ? band_width_ : margin_, &faces_,
                 band(), deep());
  BoundaryMeshStats mesh_stats;
  BuildBoundaryMesh(faces_, occ, true, &mesh_stats, &triangle_face_, &mesh_scratch_, &lattice_);
  result_.stats.tjunctions_split = mesh_stats.tjunctions_split;
  lattice_.ToMesh(&mesh_);
}

void ChunkPipeline::SmoothAndNormals() {
  const WorldSpec& spec = field_->world().spec();
  BuildAdjacency(mesh_.triangles, mesh_.positions.size(), &adjacency_scratch_, &adjacency_);
  LaplacianSmooth(adjacency_, spec.lambda, spec.smooth_iterations, &mesh_.positions, &smooth_next_);
  ComputeVertexNormals(mesh_, NormalWeighting::kInverseArea, &normals_scratch_, &normals_);
  if (!spec.surface_projection) return;
  // Every vertex the chunk's output reads onto the field's surface along its smoothed
  // normal (surface_projection.h): the vertices of its own triangles (their positions)
  // and their neighbours (the normals of the moved mesh). Other margin vertices would
  // change nothing encoded. A vertex whose 8 voxels all lie in the coarse band is a
  // coarser chunk's vertex (scaled by 2), projected in the coarser lattice with the
  // coarser field, as that chunk projects it. Each vertex reads only its own smoothed
  // position and normal, so the order does not matter.
  project_.assign(mesh_.positions.size(), 0);
  for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
    if (triangle_face_[t] >= own_faces_) continue;
    for (uint32_t v : mesh_.triangles[t]) project_[v] = 1;
  }
  for (size_t v = 0; v < mesh_.positions.size(); ++v) {
    if (project_[v] != 1) continue;
    for (uint32_t i = adjacency_.offsets[v]; i < adjacency_.offsets[v + 1]; ++i) {
      uint8_t& u = project_[adjacency_.neighbours[i]];
      if (u == 0) u = 2;
    }
  }
  const WorldField& field = field_->AtLevel(key_.level);
  const WorldField* coarse = mask_ != 0 ? &field_->AtLevel(key_.level + 1) : nullptr;
  const Occupancy occ{&window_, origin_, band()};
  smooth_next_ = mesh_.positions;
  // Group 0: projected at the chunk's level; group 1: in the coarser lattice.
  for (auto& g : project_group_) g.vertices.clear();
  for (size_t v = 0; v < mesh_.positions.size(); ++v) {
    if (project_[v] == 0) continue;
    const glm::ivec3 key2 = lattice_.vertices[v].key2;
    bool in_band = coarse != nullptr && (key2.x & 1) == 0 && (key2.y & 1) == 0 && (key2.z & 1) == 0;
    const glm::ivec3 corner = key2 / 2;
    for (int k = 0; k < 8 && in_band; ++k)
      in_band = occ.Coarse(corner - glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
    project_group_[in_band ? 1 : 0].vertices.push_back(static_cast<uint32_t>(v));
  }
  for (int g = 0; g < 2; ++g) {
    ProjectGroup& group = project_group_[g];
    const size_t count = group.vertices.size();
    if (count == 0) continue;
    group.q.resize(count);
    group.n.resize(count);
    group.out.resize(count);
    // Halving and doubling are exact: the coarser chunk's q and result, bit for bit.
    const double to_lattice = g == 0 ? 1.0 : 0.5;
    for (size_t k = 0; k < count; ++k) {
      group.q[k] = to_lattice * mesh_.positions[group.vertices[k]];
      group.n[k] = normals_[group.vertices[k]];
    }
    ProjectOntoSurface(g == 0 ? field : *coarse, group.q.data(), group.n.data(), count,
                       kSurfaceProjectionSteps, group.out.data(), &projection_scratch_[g]);
    for (size_t k = 0; k < count; ++k)
      smooth_next_[group.vertices[k]] = g == 0 ? group.out[k] : 2.0 * group.out[k];
  }
  mesh_.positions.swap(smooth_next_);
  // The triangles are those of the first normals: their canonical order is kept.
  RecomputeVertexNormals(mesh_.positions, NormalWeighting::kInverseArea, normals_scratch_,
                         &normals_);
}

void ChunkPipeline::EncodeAndHash() {
  ChunkMesh& out = result_.mesh;
  if (own_faces_ > 0) {
    // The chunk's own triangles, vertices renumbered in canonical order.
    remap_.assign(mesh_.positions.size(), UINT32_MAX);
    used_.clear();
    for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
      if (triangle_face_[t] >= own_faces_) continue;
      for (uint32_t v : mesh_.triangles[t]) {
        if (remap_[v] == UINT32_MAX) {
          remap_[v] = 0;
          used_.push_back(v);
        }
      }
    }
    std::sort(used_.begin(), used_.end());
    // The result leaves with TakeResult, so its arrays start empty each chunk: sized
    // once rather than grown by doubling.
    out.positions.reserve(used_.size());
    out.normals.reserve(used_.size());
    out.copies.reserve(used_.size());
    out.border.reserve(used_.size());
    out.triangles.reserve(mesh_.triangles.size());
    // World fixed point in level-0 voxels: a level-l lattice unit is 2^l of them. The
    // scale is a power of two, so p * scale is the level-0 product exactly (coarse_band.h).
    const int64_t unit = kPositionScale << key_.level;
    const double scale = static_cast<double>(unit);
    const glm::i64vec3 origin_q = glm::i64vec3(chunk_lo_) * unit;
    for (uint32_t v : used_) {
      remap_[v] = static_cast<uint32_t>(out.positions.size());
      const glm::dvec3& p = mesh_.positions[v];
      const glm::i64vec3 q(std::llround(p.x * scale), std::llround(p.y * scale),
                           std::llround(p.z * scale));
      out.positions.push_back(glm::ivec3(q - origin_q));
      out.normals.push_back(EncodeOctahedral(normals_[v]));
      out.copies.push_back(lattice_.vertices[v].copy);
      const glm::ivec3 local2 = lattice_.vertices[v].key2 - 2 * chunk_lo_;
      uint8_t border = 0;
      for (int a = 0; a < 3; ++a) {
        if (local2[a] == 0) border |= static_cast<uint8_t>(1u << (2 * a));
        if (local2[a] == 2 * size_) border |= static_cast<uint8_t>(1u << (2 * a + 1));
      }
      out.border.push_back(border);
    }
    for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
      if (triangle_face_[t] >= own_faces_) continue;
      const Triangle& tri = mesh_.triangles[t];
      out.triangles.push_back({remap_[tri[0]], remap_[tri[1]], remap_[tri[2]]});
    }
  }
  result_.stats.triangles = out.triangles.size();
  // The order the meshopt wire encoding reproduces (chunk_mesh.h); then the bytes the
  // hash is taken over, kept so that nobody encodes them again.
  CanonicalizeOrder(&out);
  result_.bytes = EncodeChunk(out, kGeneratorVersion);
  result_.hash = HashBytes(result_.bytes);
}

void ChunkPipeline::Run(const ChunkKey& key, uint32_t coarser_mask) {
  PhaseClock clock;
  PhaseSeconds wall, cpu;
  Classify(key, coarser_mask);
  clock.Lap(&wall.classify, &cpu.classify);
  Cleanup();
  clock.Lap(&wall.cleanup, &cpu.cleanup);
  OctreeAndFaces();
  clock.Lap(&wall.octree, &cpu.octree);
  if (has_faces()) {
    Mesh();
    clock.Lap(&wall.mesh, &cpu.mesh);
    SmoothAndNormals();
    clock.Lap(&wall.smooth, &cpu.smooth);
  }
  EncodeAndHash();
  clock.Lap(&wall.encode, &cpu.encode);
  result_.stats.wall = wall;
  result_.stats.cpu = cpu;
}

}  // namespace cave
