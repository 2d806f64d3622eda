#include "common/chunk/chunk_generator.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <chrono>
#include <cmath>
#include <vector>

#include "common/chunk/chunk_encoding.h"
#include "common/octree/flood_fill.h"
#include "common/octree/octree.h"
#include "common/surface/boundary_face.h"
#include "common/surface/boundary_mesh.h"
#include "common/surface/laplacian_smoothing.h"
#include "common/surface/vertex_normals.h"

namespace cave {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int FloorDiv(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// The classification window of a chunk, cleaned up.
struct Window {
  VoxelGrid grid;     // final classification, valid over the chunk grown by margin + 1
  glm::ivec3 origin;  // world voxel of grid voxel (0, 0, 0)
};

struct Geometry {
  int size;    // S
  int margin;  // M = K + 2, also the finest band B
  int halo;    // H
};

Geometry GeometryOf(const WorldSpec& spec) {
  return {spec.chunk_size, spec.smooth_iterations + 2, spec.cleanup_extent};
}

Window CleanWindow(const WorldField& field, const ChunkKey& key, const Geometry& g,
                   ChunkStats* stats) {
  const int reach = g.margin + 1 + 2 * g.halo;
  Window w;
  w.origin = key.Origin(g.size) - reach;
  const glm::ivec3 size(g.size + 2 * reach);
  auto t0 = std::chrono::steady_clock::now();
  field.Classify(w.origin, size, &w.grid, &stats->classify);
  stats->seconds_classify = SecondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  const glm::ivec3 chunk_lo(reach), chunk_size(g.size);
  // Stone components over the whole window: right for the window shrunk by H.
  FlipSmallComponents(&w.grid, true, g.halo, glm::ivec3(0), size, chunk_lo, chunk_size,
                      &stats->stone_pass);
  // Air components over that shrunk window: right for the window shrunk by 2H, which
  // is the chunk grown by M + 1.
  FlipSmallComponents(&w.grid, false, g.halo, glm::ivec3(g.halo), size - 2 * g.halo, chunk_lo,
                      chunk_size, &stats->air_pass);
  stats->seconds_cleanup = SecondsSince(t0);
  return w;
}

// Unit faces of the margin shell: every air voxel of the chunk grown by M, outside the
// chunk, against each stone neighbour. They are what the neighbouring chunks have in
// their finest band.
void AddMarginFaces(const Occupancy& occ, const glm::ivec3& chunk_lo, int size, int margin,
                    std::vector<BoundaryFace>* faces) {
  const glm::ivec3 lo = chunk_lo - margin, hi = chunk_lo + size + margin;
  const glm::ivec3 clo = chunk_lo, chi = chunk_lo + size;
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) {
        const glm::ivec3 v(x, y, z);
        const bool inside =
            x >= clo.x && y >= clo.y && z >= clo.z && x < chi.x && y < chi.y && z < chi.z;
        if (inside || occ.Stone(v)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = -1; side <= 1; side += 2) {
            glm::ivec3 w = v;
            w[axis] += side;
            if (!occ.Stone(w)) continue;
            BoundaryFace f;
            f.axis = static_cast<uint8_t>(axis);
            f.plane = side > 0 ? v[axis] + 1 : v[axis];
            f.u0 = v[(axis + 1) % 3];
            f.v0 = v[(axis + 2) % 3];
            f.size = 1;
            f.normal_positive = side < 0;  // the air voxel is on the + side of the plane
            faces->push_back(f);
          }
        }
      }
}

}  // namespace

ChunkKey ChunkOfVoxel(const glm::ivec3& v, int chunk_size) {
  return {FloorDiv(v.x, chunk_size), FloorDiv(v.y, chunk_size), FloorDiv(v.z, chunk_size)};
}

VoxelGrid FinalChunkClassification(const WorldField& field, const ChunkKey& key) {
  const Geometry g = GeometryOf(field.world().spec());
  ChunkStats stats;
  const Window w = CleanWindow(field, key, g, &stats);
  VoxelGrid out(g.size, g.size, g.size, false);
  const glm::ivec3 off = key.Origin(g.size) - w.origin;
  for (int z = 0; z < g.size; ++z)
    for (int y = 0; y < g.size; ++y)
      for (int x = 0; x < g.size; ++x)
        out.Set(x, y, z, w.grid.Get(x + off.x, y + off.y, z + off.z));
  return out;
}

GeneratedChunk GenerateChunk(const WorldField& field, const ChunkKey& key) {
  const auto start = std::chrono::steady_clock::now();
  const WorldSpec& spec = field.world().spec();
  const Geometry g = GeometryOf(spec);
  GeneratedChunk out;
  ChunkStats& st = out.stats;
  out.mesh.key = key;
  out.mesh.chunk_size = g.size;
  const Window w = CleanWindow(field, key, g, &st);
  const Occupancy occ{&w.grid, w.origin};
  const glm::ivec3 chunk_lo = key.Origin(g.size);

  // 3. The chunk's octree (3.2): every stone voxel of the chunk inserted bottom-up
  // (connectivity was settled by the cleanup, so there is no seed to fill from).
  auto t0 = std::chrono::steady_clock::now();
  const int depth = std::countr_zero(static_cast<unsigned>(g.size)) + 1;
  Octree tree(depth);
  for (int z = 0; z < g.size; ++z)
    for (int y = 0; y < g.size; ++y)
      for (int x = 0; x < g.size; ++x) {
        if (occ.Stone(chunk_lo + glm::ivec3(x, y, z))) tree.InsertStone(x, y, z);
      }
  tree.Trim();
  const int band = g.margin;
  tree.Refine([&](const OctreeNode& n, int s) {
    const int lo[3] = {n.x, n.y, n.z};
    for (int a = 0; a < 3; ++a) {
      if (lo[a] < band || lo[a] + s > g.size - band) return true;
    }
    return false;
  });
  // 4. Boundary faces: the air flood fill from every air leaf, the outside read from
  // the shared classification.
  std::vector<uint32_t> seeds;
  for (uint32_t id : tree.Leaves()) {
    if (tree.node(id).material == Material::kAir) seeds.push_back(id);
  }
  FloodFillAir(&tree, seeds, [&](const glm::ivec3& v) { return occ.Stone(chunk_lo + v); });
  std::vector<BoundaryFace> faces = CollectBoundaryFaces(tree, chunk_lo);
  st.seconds_octree = SecondsSince(t0);
  const size_t own_faces = faces.size();
  st.faces = own_faces;
  if (own_faces == 0) {
    out.bytes = EncodeChunk(out.mesh, kGeneratorVersion);
    out.hash = HashBytes(out.bytes);
    st.seconds = SecondsSince(start);
    return out;
  }

  // 5. The mesh over the chunk and its margin.
  t0 = std::chrono::steady_clock::now();
  AddMarginFaces(occ, chunk_lo, g.size, g.margin, &faces);
  BoundaryMeshStats mesh_stats;
  std::vector<uint32_t> triangle_face;
  const LatticeMesh lattice = BuildBoundaryMesh(faces, occ, true, &mesh_stats, &triangle_face);
  st.tjunctions_split = mesh_stats.tjunctions_split;
  Mesh mesh = lattice.ToMesh();
  st.seconds_mesh = SecondsSince(t0);

  // 6. Smoothing and normals on the extended mesh.
  t0 = std::chrono::steady_clock::now();
  const VertexAdjacency adjacency = BuildAdjacency(mesh.triangles, mesh.positions.size());
  LaplacianSmooth(adjacency, spec.lambda, spec.smooth_iterations, &mesh.positions);
  const std::vector<glm::dvec3> normals = ComputeVertexNormals(mesh);
  st.seconds_smooth = SecondsSince(t0);

  // 7. The chunk's own triangles, vertices renumbered in lattice order (CanonicalizeOrder
  // then gives the canonical order).
  std::vector<uint32_t> remap(mesh.positions.size(), UINT32_MAX);
  std::vector<uint32_t> used;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (triangle_face[t] >= own_faces) continue;
    for (uint32_t v : mesh.triangles[t]) {
      if (remap[v] == UINT32_MAX) {
        remap[v] = 0;
        used.push_back(v);
      }
    }
  }
  std::sort(used.begin(), used.end());
  const glm::i64vec3 origin_q = glm::i64vec3(chunk_lo) * kPositionScale;
  for (uint32_t v : used) {
    remap[v] = static_cast<uint32_t>(out.mesh.positions.size());
    const glm::dvec3& p = mesh.positions[v];
    const glm::i64vec3 q(std::llround(p.x * kPositionScale), std::llround(p.y * kPositionScale),
                         std::llround(p.z * kPositionScale));
    out.mesh.positions.push_back(glm::ivec3(q - origin_q));
    out.mesh.normals.push_back(EncodeOctahedral(normals[v]));
    out.mesh.copies.push_back(lattice.vertices[v].copy);
    const glm::ivec3 local2 = lattice.vertices[v].key2 - 2 * chunk_lo;
    uint8_t border = 0;
    for (int a = 0; a < 3; ++a) {
      if (local2[a] == 0) border |= static_cast<uint8_t>(1u << (2 * a));
      if (local2[a] == 2 * g.size) border |= static_cast<uint8_t>(1u << (2 * a + 1));
    }
    out.mesh.border.push_back(border);
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (triangle_face[t] >= own_faces) continue;
    const Triangle& tri = mesh.triangles[t];
    out.mesh.triangles.push_back({remap[tri[0]], remap[tri[1]], remap[tri[2]]});
  }
  st.triangles = out.mesh.triangles.size();
  CanonicalizeOrder(&out.mesh);
  out.bytes = EncodeChunk(out.mesh, kGeneratorVersion);
  out.hash = HashBytes(out.bytes);
  st.seconds = SecondsSince(start);
  return out;
}

}  // namespace cave
