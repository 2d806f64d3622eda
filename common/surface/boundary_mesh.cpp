#include "common/surface/boundary_mesh.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdlib>
#include <tuple>

#include <glm/common.hpp>

#include "common/surface/corner_fans.h"
#include "common/surface/crack_patch.h"

namespace cave {
namespace {

using TriangleKeys = std::array<SurfaceVertex, 3>;

// Face corners sorted three ways, one per axis, so that the corners lying on any
// axis-parallel lattice line come out as one sorted run.
class CornerIndex {
 public:
  explicit CornerIndex(std::vector<glm::ivec3> corners) {
    for (int axis = 0; axis < 3; ++axis) {
      by_axis_[axis] = corners;
      std::sort(by_axis_[axis].begin(), by_axis_[axis].end(), Less{axis});
      by_axis_[axis].erase(std::unique(by_axis_[axis].begin(), by_axis_[axis].end()),
                           by_axis_[axis].end());
    }
  }

  // Coordinates along `axis` of the corners on the line through p parallel to `axis`,
  // strictly between lo and hi, ascending.
  void OnLine(const glm::ivec3& p, int axis, int lo, int hi, std::vector<int>* out) const {
    out->clear();
    const std::vector<glm::ivec3>& v = by_axis_[axis];
    glm::ivec3 first = p;
    first[axis] = lo + 1;
    for (auto it = std::lower_bound(v.begin(), v.end(), first, Less{axis}); it != v.end(); ++it) {
      if ((*it)[(axis + 1) % 3] != p[(axis + 1) % 3] ||
          (*it)[(axis + 2) % 3] != p[(axis + 2) % 3] || (*it)[axis] >= hi) {
        break;
      }
      out->push_back((*it)[axis]);
    }
  }

 private:
  struct Less {
    int axis;
    bool operator()(const glm::ivec3& a, const glm::ivec3& b) const {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      return std::tie(a[u], a[v], a[axis]) < std::tie(b[u], b[v], b[axis]);
    }
  };
  std::array<std::vector<glm::ivec3>, 3> by_axis_;
};

class FaceMesher {
 public:
  FaceMesher(const Occupancy& occupancy, const CornerIndex* corners, BoundaryMeshStats* stats)
      : occ_(occupancy), corners_(corners), stats_(stats) {}

  // The four corners of `f`, counter-clockwise seen from the air.
  static std::array<glm::ivec3, 4> Corners(const BoundaryFace& f) {
    static constexpr int kCcw[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    std::array<glm::ivec3, 4> out;
    for (int i = 0; i < 4; ++i) {
      const int k = f.normal_positive ? i : (4 - i) % 4;  // reversed for -axis normals
      glm::ivec3 p(0);
      p[f.axis] = f.plane;
      p[(f.axis + 1) % 3] = f.u0 + kCcw[k][0] * f.size;
      p[(f.axis + 2) % 3] = f.v0 + kCcw[k][1] * f.size;
      out[i] = p;
    }
    return out;
  }

  // The vertex of face `f` at lattice point q on its boundary: the fan of the unit face
  // of `f` whose corner q is (the quadrant of f at q).
  SurfaceVertex VertexAt(const BoundaryFace& f, const glm::ivec3& q) const {
    const int u = (f.axis + 1) % 3, v = (f.axis + 2) % 3;
    const int ou = q[u] < f.u0 + f.size ? 1 : 0;
    const int ov = q[v] < f.v0 + f.size ? 1 : 0;
    const int fan = CornerFan(occ_.CornerConfig(q), UnitFaceIndex(f.axis, ou, ov));
    assert(fan >= 0 && "face does not separate stone from air");
    return SurfaceVertex{q * 2, static_cast<uint8_t>(fan)};
  }

  void Mesh(const BoundaryFace& f, bool patch, std::vector<TriangleKeys>* out) {
    const std::array<glm::ivec3, 4> c = Corners(f);
    local_.clear();
    for (const glm::ivec3& p : c) local_.push_back(VertexAt(f, p));
    std::array<std::vector<uint32_t>, 4> edge;
    if (patch) {
      for (int i = 0; i < 4; ++i) {
        EdgePoints(f, c[i], c[(i + 1) % 4], &edge[i]);
      }
    }
    tris_.clear();
    SplitTriangle(0, 1, 2, edge[0], edge[1], {}, &tris_);
    SplitTriangle(0, 2, 3, {}, edge[2], edge[3], &tris_);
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
    glm::ivec3 p = a;
    while (p != b) {
      glm::ivec3 q = p;
      q[axis] += step;
      int code = -1;
      if (AlternatingAirSide(f, glm::min(p, q), axis, &code)) {
        Add(SurfaceVertex{p + q, static_cast<uint8_t>(kMidpointCopyBase + code)}, out);
        ++stats_->alternating_edge_splits;
      }
      if (q != b && next_corner < line_.size() && line_[next_corner] == q[axis]) {
        Add(VertexAt(f, q), out);
        ++stats_->tjunctions_split;
        ++next_corner;
      }
      p = q;
    }
  }

  // Whether the four voxels around the unit edge from lattice point p along `axis`
  // alternate stone and air; if so *code names the air voxel of face f among them.
  bool AlternatingAirSide(const BoundaryFace& f, const glm::ivec3& p, int axis, int* code) const {
    const int c = (axis + 1) % 3, dd = (axis + 2) % 3;
    static constexpr int kCycle[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    uint8_t ring = 0;
    for (int i = 0; i < 4; ++i) {
      glm::ivec3 v = p;
      v[c] += kCycle[i][0] - 1;
      v[dd] += kCycle[i][1] - 1;
      if (occ_.Stone(v)) ring |= static_cast<uint8_t>(1u << i);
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

  void Add(const SurfaceVertex& v, std::vector<uint32_t>* out) {
    out->push_back(static_cast<uint32_t>(local_.size()));
    local_.push_back(v);
  }

  const Occupancy& occ_;
  const CornerIndex* corners_;
  std::vector<int> line_;
  BoundaryMeshStats* stats_;
  std::vector<SurfaceVertex> local_;
  std::vector<Triangle> tris_;
};

}  // namespace

LatticeMesh BuildBoundaryMesh(const std::vector<BoundaryFace>& faces, const Occupancy& occupancy,
                              bool patch, BoundaryMeshStats* stats,
                              std::vector<uint32_t>* triangle_face) {
  BoundaryMeshStats local_stats;
  local_stats.faces = faces.size();
  local_stats.triangles_before_patch = 2 * faces.size();
  // The corner positions of all faces: the points the edge search looks for.
  std::vector<glm::ivec3> corner_points;
  corner_points.reserve(4 * faces.size());
  for (const BoundaryFace& f : faces) {
    for (const glm::ivec3& p : FaceMesher::Corners(f)) corner_points.push_back(p);
  }
  const CornerIndex corners(std::move(corner_points));
  FaceMesher mesher(occupancy, &corners, &local_stats);

  std::vector<TriangleKeys> keyed;
  keyed.reserve(2 * faces.size());
  if (triangle_face != nullptr) triangle_face->clear();
  for (size_t i = 0; i < faces.size(); ++i) {
    mesher.Mesh(faces[i], patch, &keyed);
    if (triangle_face != nullptr) triangle_face->resize(keyed.size(), static_cast<uint32_t>(i));
  }

  // Canonical numbering: vertices sorted by (key, copy).
  LatticeMesh mesh;
  mesh.vertices.reserve(keyed.size());
  for (const TriangleKeys& t : keyed) mesh.vertices.insert(mesh.vertices.end(), t.begin(), t.end());
  std::sort(mesh.vertices.begin(), mesh.vertices.end());
  mesh.vertices.erase(std::unique(mesh.vertices.begin(), mesh.vertices.end()), mesh.vertices.end());
  auto index_of = [&](const SurfaceVertex& v) {
    return static_cast<uint32_t>(std::lower_bound(mesh.vertices.begin(), mesh.vertices.end(), v) -
                                 mesh.vertices.begin());
  };
  mesh.triangles.reserve(keyed.size());
  for (const TriangleKeys& t : keyed) {
    mesh.triangles.push_back({index_of(t[0]), index_of(t[1]), index_of(t[2])});
  }
  if (stats != nullptr) *stats = local_stats;
  return mesh;
}

}  // namespace cave
