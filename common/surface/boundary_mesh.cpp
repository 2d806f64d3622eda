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

bool KeyLess(const glm::ivec3& a, const glm::ivec3& b) {
  return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
}

class FaceMesher {
 public:
  FaceMesher(const Occupancy& occupancy, const std::vector<glm::ivec3>* corners,
             BoundaryMeshStats* stats)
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
        EdgePoints(f, c[i] * 2, c[(i + 1) % 4] * 2, &edge[i]);
      }
    }
    tris_.clear();
    SplitTriangle(0, 1, 2, edge[0], edge[1], {}, &tris_);
    SplitTriangle(0, 2, 3, {}, edge[2], edge[3], &tris_);
    for (const Triangle& t : tris_) out->push_back({local_[t[0]], local_[t[1]], local_[t[2]]});
  }

 private:
  bool IsCorner(const glm::ivec3& key2) const {
    return std::binary_search(corners_->begin(), corners_->end(), key2, KeyLess);
  }

  // Fig. 4.4 on integer keys (a2, b2 in half-voxel units), appending the interior
  // points of the edge in order from a2 to b2 as local indices.
  void EdgePoints(const BoundaryFace& f, const glm::ivec3& a2, const glm::ivec3& b2,
                  std::vector<uint32_t>* out) {
    const glm::ivec3 d = b2 - a2;
    const int axis = d.x != 0 ? 0 : (d.y != 0 ? 1 : 2);
    const int length2 = std::abs(d[axis]);
    const glm::ivec3 mid2 = (a2 + b2) / 2;
    // Fig. 4.4 asks whether the midpoint "exists in vertexList": any vertex there, of
    // any sheet. The face then takes its own fan's vertex at that point, so that two
    // sheets touching along an edge both have a vertex wherever either has one.
    if (length2 >= 4 && IsCorner(mid2)) {
      const SurfaceVertex m = VertexAt(f, mid2 / 2);
      EdgePoints(f, a2, mid2, out);
      Add(m, out);
      ++stats_->tjunctions_split;
      EdgePoints(f, mid2, b2, out);
      return;
    }
    // No vertex inside: the voxels around the edge are the same all along it. If they
    // alternate, the face gets its own air side's midpoint.
    int code = -1;
    if (AlternatingAirSide(f, glm::min(a2, b2) / 2, axis, &code)) {
      Add(SurfaceVertex{mid2, static_cast<uint8_t>(kMidpointCopyBase + code)}, out);
      ++stats_->alternating_edge_splits;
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
  const std::vector<glm::ivec3>* corners_;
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
  // The corner positions of all faces (in key units): what the midpoint search asks for.
  std::vector<glm::ivec3> corners;
  corners.reserve(4 * faces.size());
  for (const BoundaryFace& f : faces) {
    for (const glm::ivec3& p : FaceMesher::Corners(f)) corners.push_back(p * 2);
  }
  std::sort(corners.begin(), corners.end(), KeyLess);
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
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
  mesh.vertices.reserve(corners.size());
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
