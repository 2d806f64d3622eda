#include "common/surface/boundary_mesh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cstdlib>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "common/surface/corner_fans.h"
#include "common/surface/crack_patch.h"

namespace cave {
namespace {

using TriangleKeys = std::array<SurfaceVertex, 3>;

// The lattice points where some face has a corner, as a bitmap over their bounding box
// (one bit per point; for a chunk and its margin about 41^3 bits, for a single model of
// N^3 voxels (N + 1)^3 bits, the size of its own voxel grid): building it and asking a
// point are O(1), so the edge search costs only the points of each edge.
class CornerIndex {
 public:
  // `storage` holds the bitmap (reused from call to call); it must outlive the index.
  CornerIndex(const std::vector<glm::ivec3>& corners, std::vector<uint64_t>* storage)
      : bits_(*storage) {
    bits_.clear();
    if (corners.empty()) return;
    lo_ = hi_ = corners.front();
    for (const glm::ivec3& p : corners) {
      lo_ = glm::min(lo_, p);
      hi_ = glm::max(hi_, p);
    }
    dims_ = hi_ - lo_ + 1;
    bits_.assign((static_cast<size_t>(dims_.x) * dims_.y * dims_.z + 63) / 64, 0);
    for (const glm::ivec3& p : corners) {
      const size_t i = Index(p);
      bits_[i >> 6] |= uint64_t{1} << (i & 63);
    }
  }

  bool Has(const glm::ivec3& p) const {
    if (bits_.empty() || glm::any(glm::lessThan(p, lo_)) || glm::any(glm::greaterThan(p, hi_)))
      return false;
    const size_t i = Index(p);
    return (bits_[i >> 6] >> (i & 63)) & 1;
  }

  // Coordinates along `axis` of the corners on the line through p parallel to `axis`,
  // strictly between lo and hi, ascending.
  // Precondition: p lies in the box (it is a corner). Walks the bitmap with a stride
  // rather than writing q[axis] and reading q whole per point (a store-forwarding stall
  // per point).
  void OnLine(const glm::ivec3& p, int axis, int lo, int hi, std::vector<int>* out) const {
    out->clear();
    if (hi - lo < 2 || bits_.empty()) return;
    const int c0 = std::max(lo + 1, lo_[axis]), c1 = std::min(hi - 1, hi_[axis]);
    if (c0 > c1) return;
    const int64_t stride = axis == 0 ? 1
                           : axis == 1
                               ? int64_t{dims_.x}
                               : static_cast<int64_t>(dims_.x) * static_cast<int64_t>(dims_.y);
    int64_t i = static_cast<int64_t>(Index(p)) + (c0 - p[axis]) * stride;
    for (int c = c0; c <= c1; ++c, i += stride) {
      if ((bits_[static_cast<size_t>(i) >> 6] >> (i & 63)) & 1) out->push_back(c);
    }
  }

  size_t points() const { return static_cast<size_t>(dims_.x) * dims_.y * dims_.z; }
  // Index of a point of the box (precondition: inside it).
  size_t Index(const glm::ivec3& p) const {
    const glm::ivec3 d = p - lo_;
    return static_cast<size_t>(d.x) +
           static_cast<size_t>(dims_.x) *
               (static_cast<size_t>(d.y) + static_cast<size_t>(dims_.y) * d.z);
  }

 private:
  glm::ivec3 lo_{0}, hi_{0}, dims_{0};
  std::vector<uint64_t>& bits_;
};

// Sorts the pairs (keys[i], payload[i]) by key, stably; every key < 2^bits. LSD radix
// sort, one histogram pass for all digits, then one scatter pass per digit of up to 9
// bits: a few linear passes instead of a comparison sort. (13-bit digits meant two
// passes for a chunk's 26-bit keys but 8192 scatter targets for ~20k keys, nearly every
// write a cache miss; 512 targets stay in L1, so three passes cost less than two.)
// `k2`, `p2` and `count` are working buffers.
void RadixSortPairs(std::vector<uint64_t>* keys, std::vector<uint32_t>* payload, int bits,
                    std::vector<uint64_t>* k2_buffer, std::vector<uint32_t>* p2_buffer,
                    std::vector<uint32_t>* count_buffer) {
  constexpr int kMaxDigit = 9;
  const int passes = std::max(1, (bits + kMaxDigit - 1) / kMaxDigit);
  const int digit = (bits + passes - 1) / passes;
  const size_t buckets = size_t{1} << digit, mask = buckets - 1;
  const size_t n = keys->size();
  std::vector<uint32_t>& count = *count_buffer;
  count.assign(buckets * passes, 0);
  for (uint64_t k : *keys)
    for (int d = 0; d < passes; ++d) ++count[d * buckets + ((k >> (d * digit)) & mask)];
  std::vector<uint64_t>& k2 = *k2_buffer;
  std::vector<uint32_t>& p2 = *p2_buffer;
  k2.resize(n);
  p2.resize(n);
  for (int d = 0; d < passes; ++d) {
    uint32_t* c = count.data() + d * buckets;
    uint32_t sum = 0;
    for (size_t b = 0; b < buckets; ++b) {
      const uint32_t here = c[b];
      c[b] = sum;
      sum += here;
    }
    const int shift = d * digit;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t at = c[((*keys)[i] >> shift) & mask]++;
      k2[at] = (*keys)[i];
      p2[at] = (*payload)[i];
    }
    keys->swap(k2);
    payload->swap(p2);
  }
}

class FaceMesher {
 public:
  FaceMesher(const Occupancy& occupancy, const CornerIndex* corners, BoundaryMeshStats* stats,
             BoundaryMeshScratch* scratch)
      : occ_(occupancy),
        corners_(corners),
        line_(scratch->line),
        stats_(stats),
        local_(scratch->local),
        tris_(scratch->tris),
        config_(scratch->config),
        edge_(scratch->edge) {
    config_.clear();
    // A lattice point is a corner of about four faces: remember its configuration over
    // the corners' box (a chunk's is ~41^3 points; larger boxes compute every time).
    if (corners->points() <= kMaxCachedPoints) config_.assign(corners->points(), -1);
  }

  // The four corners of `f`, counter-clockwise seen from the air.
  static std::array<glm::ivec3, 4> Corners(const BoundaryFace& f) {
    static constexpr int kCcw[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    std::array<glm::ivec3, 4> out;
    for (int i = 0; i < 4; ++i) {
      const int k = f.normal_positive ? i : (4 - i) % 4;  // reversed for -axis normals
      // u = axis + 1, v = axis + 2 (mod 3), chosen without indexing a vector by a
      // runtime axis (writing components through memory and reading the vector whole
      // stalled store forwarding: this was the mesh's hottest line).
      const int cu = f.u0 + kCcw[k][0] * f.size, cv = f.v0 + kCcw[k][1] * f.size;
      const int a = f.axis;
      out[i] =
          glm::ivec3(a == 0 ? f.plane : (a == 1 ? cv : cu), a == 0 ? cu : (a == 1 ? f.plane : cv),
                     a == 0 ? cv : (a == 1 ? cu : f.plane));
    }
    return out;
  }

  // The vertex of face `f` at lattice point q on its boundary: the fan of the unit face
  // of `f` whose corner q is (the quadrant of f at q).
  SurfaceVertex VertexAt(const BoundaryFace& f, const glm::ivec3& q) {
    const int u = (f.axis + 1) % 3, v = (f.axis + 2) % 3;
    const int ou = q[u] < f.u0 + f.size ? 1 : 0;
    const int ov = q[v] < f.v0 + f.size ? 1 : 0;
    const int fan = CornerFan(Config(q), UnitFaceIndex(f.axis, ou, ov));
    assert(fan >= 0 && "face does not separate stone from air");
    return SurfaceVertex{q * 2, static_cast<uint8_t>(fan)};
  }

  void Mesh(const BoundaryFace& f, bool patch, std::vector<TriangleKeys>* out) {
    const std::array<glm::ivec3, 4> c = Corners(f);
    local_.clear();
    for (const glm::ivec3& p : c) local_.push_back(VertexAt(f, p));
    std::array<std::vector<uint32_t>, 4>& edge = edge_;
    for (int i = 0; i < 4; ++i) {
      edge[i].clear();
      if (patch) EdgePoints(f, c[i], c[(i + 1) % 4], &edge[i]);
    }
    tris_.clear();
    SplitTriangle(0, 1, 2, edge[0], edge[1], none_, &tris_);
    SplitTriangle(0, 2, 3, none_, edge[2], edge[3], &tris_);
    for (const Triangle& t : tris_) out->push_back({local_[t[0]], local_[t[1]], local_[t[2]]});
  }

 private:
  // The points of face f's edge from a to b (lattice points) that split it, in order
  // from a to b, as local indices:
  // - every lattice point of the edge where any face has a corner (a T-junction), as
  //   f's own vertex there. Fig. 4.4 finds them by recursive midpoint search, assuming
  //   that if an edge holds any such point its midpoint is one; that fails where the
  //   faces across the edge cover only part of it (a small cell against the edge
  //   between two large faces), so we take all corners on the edge's line instead;
  // - the per-air-side midpoint of every unit piece of the edge whose four voxels
  //   alternate stone and air (corner_fans.h).
  void EdgePoints(const BoundaryFace& f, const glm::ivec3& a, const glm::ivec3& b,
                  std::vector<uint32_t>* out) {
    const glm::ivec3 d = b - a;
    const int axis = d.x != 0 ? 0 : (d.y != 0 ? 1 : 2);
    const int step = d[axis] > 0 ? 1 : -1;
    corners_->OnLine(a, axis, std::min(a[axis], b[axis]), std::max(a[axis], b[axis]), &line_);
    if (step < 0) std::reverse(line_.begin(), line_.end());
    size_t next_corner = 0;
    // Unit steps p -> q = p + dir from a to b, the vectors built whole (no write of one
    // component through memory followed by a whole read: store forwarding stalls).
    const glm::ivec3 dir(axis == 0 ? step : 0, axis == 1 ? step : 0, axis == 2 ? step : 0);
    const int steps = std::abs(d[axis]);
    glm::ivec3 p = a;
    for (int k = 1; k <= steps; ++k) {
      const glm::ivec3 q = p + dir;
      int code = -1;
      if (AlternatingAirSide(f, step > 0 ? p : q, step > 0 ? q : p, axis, &code)) {
        if (!occ_.CoarseEdge(step > 0 ? p : q, axis)) {
          Add(SurfaceVertex{p + q, static_cast<uint8_t>(kMidpointCopyBase + code)}, out);
          ++stats_->alternating_edge_splits;
        } else if ((p[axis] & 1) == 0) {
          // A coarser level's unit edge [p, p + 2 * dir]: one midpoint, at q, as the
          // coarser chunk puts it (coarse_band.h); nothing on its second half.
          Add(SurfaceVertex{2 * q, static_cast<uint8_t>(kMidpointCopyBase + code)}, out);
          ++stats_->alternating_edge_splits;
        }
      }
      const int qa = a[axis] + k * step;  // q[axis]
      if (k < steps && next_corner < line_.size() && line_[next_corner] == qa) {
        Add(VertexAt(f, q), out);
        ++stats_->tjunctions_split;
        ++next_corner;
      }
      p = q;
    }
  }

  // Whether the four voxels around the unit edge from lattice point p along `axis`
  // alternate stone and air; if so *code names the air voxel of face f among them.
  // `hi` = p + 1 along `axis`, a point of f's edge: its eight voxels p_hi - 1 + o with
  // o[axis] = 0 are exactly the four around the edge, so the ring comes from its cached
  // configuration instead of four voxel reads.
  bool AlternatingAirSide(const BoundaryFace& f, const glm::ivec3& p, const glm::ivec3& hi,
                          int axis, int* code) {
    const int c = (axis + 1) % 3, dd = (axis + 2) % 3;
    static constexpr int kCycle[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const uint8_t config = Config(hi);
    uint8_t ring = 0;
    for (int i = 0; i < 4; ++i) {
      const int bit = kCycle[i][0] << c | kCycle[i][1] << dd;
      ring |= static_cast<uint8_t>(((config >> bit) & 1u) << i);
    }
    if (!IsAlternatingRing(ring)) return false;
    // The face's air voxel: across the plane on the normal's side, and on the face's
    // side of the edge in the face's other in-plane axis.
    glm::ivec3 o(0);
    o[f.axis] = f.normal_positive ? 1 : 0;
    const int w = f.axis == c ? dd : c;
    const int lo_w = w == (f.axis + 1) % 3 ? f.u0 : f.v0;
    o[w] = p[w] == lo_w ? 1 : 0;
    *code = o[c] + 2 * o[dd];
    return true;
  }

  static constexpr size_t kMaxCachedPoints = size_t{1} << 21;

  // Occupancy::CornerConfig(q), cached; q lies in the corners' box (a corner or a point
  // of a face edge).
  uint8_t Config(const glm::ivec3& q) {
    if (config_.empty()) return occ_.CornerConfig(q);
    int16_t& c = config_[corners_->Index(q)];
    if (c < 0) c = occ_.CornerConfig(q);
    return static_cast<uint8_t>(c);
  }

  void Add(const SurfaceVertex& v, std::vector<uint32_t>* out) {
    out->push_back(static_cast<uint32_t>(local_.size()));
    local_.push_back(v);
  }

  // The buffers are the scratch's (reused from face to face and from call to call).
  const Occupancy& occ_;
  const CornerIndex* corners_;
  std::vector<int>& line_;
  BoundaryMeshStats* stats_;
  std::vector<SurfaceVertex>& local_;
  std::vector<Triangle>& tris_;
  std::vector<int16_t>& config_;  // per point of the corners' box, -1 until computed
  std::array<std::vector<uint32_t>, 4>& edge_;
  const std::vector<uint32_t> none_;
};

}  // namespace

LatticeMesh BuildBoundaryMesh(const std::vector<BoundaryFace>& faces, const Occupancy& occupancy,
                              bool patch, BoundaryMeshStats* stats,
                              std::vector<uint32_t>* triangle_face) {
  BoundaryMeshScratch scratch;
  LatticeMesh mesh;
  BuildBoundaryMesh(faces, occupancy, patch, stats, triangle_face, &scratch, &mesh);
  return mesh;
}

void BuildBoundaryMesh(const std::vector<BoundaryFace>& faces, const Occupancy& occupancy,
                       bool patch, BoundaryMeshStats* stats, std::vector<uint32_t>* triangle_face,
                       BoundaryMeshScratch* scratch, LatticeMesh* out) {
  BoundaryMeshStats local_stats;
  local_stats.faces = faces.size();
  local_stats.triangles_before_patch = 2 * faces.size();
  // The corner positions of all faces: the points the edge search looks for.
  std::vector<glm::ivec3>& corner_points = scratch->corner_points;
  corner_points.clear();
  corner_points.reserve(4 * faces.size());
  for (const BoundaryFace& f : faces) {
    for (const glm::ivec3& p : FaceMesher::Corners(f)) corner_points.push_back(p);
  }
  const CornerIndex corners(corner_points, &scratch->corner_bits);
  FaceMesher mesher(occupancy, &corners, &local_stats, scratch);

  std::vector<TriangleKeys>& keyed = scratch->keyed;
  keyed.clear();
  keyed.reserve(2 * faces.size());
  if (triangle_face != nullptr) triangle_face->clear();
  for (size_t i = 0; i < faces.size(); ++i) {
    mesher.Mesh(faces[i], patch, &keyed);
    if (triangle_face != nullptr) triangle_face->resize(keyed.size(), static_cast<uint32_t>(i));
  }

  // Canonical numbering: vertices sorted by (key, copy). Every key lies within the
  // corners' bounding box (edge midpoints between two corners), so (key - 2 * lo, copy)
  // packs into one integer whose order is that of SurfaceVertex: x, y, z, copy. The
  // packed keys of all triangle corners are radix-sorted with their slots, which gives
  // the unique vertices in order and every slot's index in one pass.
  LatticeMesh& mesh = *out;
  mesh.vertices.clear();
  glm::ivec3 lo2(0), hi2(0);
  if (!corner_points.empty()) {
    lo2 = hi2 = corner_points.front();
    for (const glm::ivec3& p : corner_points) {
      lo2 = glm::min(lo2, p);
      hi2 = glm::max(hi2, p);
    }
    lo2 *= 2;
    hi2 *= 2;
  }
  constexpr int kCopyBits = 5;  // copies < 32 (fans < 12, midpoints 16..19)
  const glm::ivec3 span = hi2 - lo2;
  const int coord_bits = std::max(
      1,
      static_cast<int>(std::bit_width(static_cast<unsigned>(std::max({span.x, span.y, span.z})))));
  assert(3 * coord_bits + kCopyBits <= 64);
  const uint64_t coord_mask = (uint64_t{1} << coord_bits) - 1;
  const auto pack = [&](const SurfaceVertex& v) {
    const glm::ivec3 d = v.key2 - lo2;
    assert(d.x >= 0 && d.y >= 0 && d.z >= 0 && d.x <= span.x && d.y <= span.y && d.z <= span.z);
    assert(v.copy < (1 << kCopyBits));
    return (((static_cast<uint64_t>(d.x) << coord_bits | static_cast<uint64_t>(d.y)) << coord_bits |
             static_cast<uint64_t>(d.z))
            << kCopyBits) |
           v.copy;
  };
  std::vector<uint64_t>& packed = scratch->packed;
  std::vector<uint32_t>& slots = scratch->slots;
  packed.clear();
  slots.clear();
  packed.reserve(3 * keyed.size());
  slots.reserve(3 * keyed.size());
  for (const TriangleKeys& t : keyed)
    for (const SurfaceVertex& v : t) {
      slots.push_back(static_cast<uint32_t>(packed.size()));
      packed.push_back(pack(v));
    }
  RadixSortPairs(&packed, &slots, 3 * coord_bits + kCopyBits, &scratch->packed2, &scratch->slots2,
                 &scratch->count);
  std::vector<uint32_t>& index = scratch->index;
  index.resize(packed.size());
  for (size_t j = 0; j < packed.size(); ++j) {
    if (j == 0 || packed[j] != packed[j - 1]) {
      const uint64_t k = packed[j];
      const glm::ivec3 d(static_cast<int>((k >> (kCopyBits + 2 * coord_bits)) & coord_mask),
                         static_cast<int>((k >> (kCopyBits + coord_bits)) & coord_mask),
                         static_cast<int>((k >> kCopyBits) & coord_mask));
      mesh.vertices.push_back(
          SurfaceVertex{d + lo2, static_cast<uint8_t>(k & ((1u << kCopyBits) - 1))});
    }
    index[slots[j]] = static_cast<uint32_t>(mesh.vertices.size() - 1);
  }
  mesh.triangles.resize(keyed.size());
  for (size_t t = 0; t < keyed.size(); ++t) {
    mesh.triangles[t] = {index[3 * t], index[3 * t + 1], index[3 * t + 2]};
  }
  if (stats != nullptr) *stats = local_stats;
}

}  // namespace cave
