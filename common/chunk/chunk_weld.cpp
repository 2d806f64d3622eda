#include "common/chunk/chunk_weld.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

namespace cave {
namespace {

using WeldKey = std::tuple<int64_t, int64_t, int64_t, uint8_t>;

// Chunk-local vertex identity inside the input list.
struct Source {
  uint32_t chunk;
  uint32_t vertex;
};

}  // namespace

WeldedRegion WeldChunks(const std::vector<const ChunkMesh*>& chunks, double voxel_size) {
  std::vector<std::pair<WeldKey, Source>> keyed;
  for (uint32_t c = 0; c < chunks.size(); ++c) {
    const ChunkMesh& m = *chunks[c];
    for (uint32_t v = 0; v < m.positions.size(); ++v) {
      const glm::i64vec3 q = m.WorldPosition(v);
      keyed.push_back({WeldKey{q.x, q.y, q.z, m.copies[v]}, Source{c, v}});
    }
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first, a.second.chunk, a.second.vertex) <
           std::tie(b.first, b.second.chunk, b.second.vertex);
  });
  std::vector<std::vector<uint32_t>> index(chunks.size());
  for (uint32_t c = 0; c < chunks.size(); ++c) index[c].resize(chunks[c]->positions.size());
  WeldedRegion out;
  for (size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      const auto& [x, y, z, copy] = keyed[i].first;
      (void)copy;
      out.mesh.positions.push_back(glm::dvec3(x, y, z) * (voxel_size / kPositionScale));
      const ChunkMesh& m = *chunks[keyed[i].second.chunk];
      out.mesh.normals.push_back(DecodeOctahedral(m.normals[keyed[i].second.vertex]));
    }
    index[keyed[i].second.chunk][keyed[i].second.vertex] =
        static_cast<uint32_t>(out.mesh.positions.size() - 1);
  }
  for (uint32_t c = 0; c < chunks.size(); ++c) {
    for (const Triangle& t : chunks[c]->triangles) {
      out.mesh.triangles.push_back({index[c][t[0]], index[c][t[1]], index[c][t[2]]});
      out.triangle_chunk.push_back(c);
    }
  }
  return out;
}

RegionReport ValidateRegion(const std::vector<const ChunkMesh*>& chunks, double voxel_size) {
  RegionReport report;
  const WeldedRegion welded = WeldChunks(chunks, voxel_size);
  report.mesh = ValidateMesh(welded.mesh);
  {
    std::map<std::tuple<int64_t, int64_t, int64_t, uint8_t>, uint32_t> normal_of;
    std::set<std::tuple<int64_t, int64_t, int64_t, uint8_t>> mismatched;
    for (const ChunkMesh* m : chunks) {
      for (size_t v = 0; v < m->positions.size(); ++v) {
        const glm::i64vec3 q = m->WorldPosition(v);
        const auto key = std::make_tuple(q.x, q.y, q.z, m->copies[v]);
        const auto [it, inserted] = normal_of.emplace(key, m->normals[v]);
        if (!inserted && it->second != m->normals[v]) mismatched.insert(key);
      }
    }
    report.normal_mismatches = mismatched.size();
  }
  // What the set covers, at any level: a cell is covered if the set holds it, one of
  // its ancestors (a coarser chunk containing it) or one of its descendants.
  std::set<ChunkKey> present, ancestors;
  for (const ChunkMesh* m : chunks) {
    present.insert(m->key);
    for (ChunkKey k = m->key; k.level < kMaxLevel;) {
      k = k.Parent();
      if (!ancestors.insert(k).second) break;
    }
  }
  const auto covered = [&](ChunkKey k) {
    if (ancestors.count(k) != 0) return true;
    for (; k.level <= kMaxLevel; k = k.Parent()) {
      if (present.count(k) != 0) return true;
    }
    return false;
  };

  // Undirected edges with the triangles (and their local corners) using them.
  struct EdgeUse {
    uint32_t a, b;  // welded vertex ids, a < b
    uint32_t triangle;
    int corner;  // the edge runs from corner to corner + 1 of the triangle
  };
  std::vector<EdgeUse> uses;
  for (uint32_t t = 0; t < welded.mesh.triangles.size(); ++t) {
    const Triangle& tri = welded.mesh.triangles[t];
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = tri[i], b = tri[(i + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), t, i});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.a, x.b, x.triangle) < std::tie(y.a, y.b, y.triangle);
  });
  // Local border masks of each triangle's corners, to judge open edges.
  std::vector<uint32_t> first_triangle(chunks.size() + 1, 0);
  for (size_t c = 0; c < chunks.size(); ++c) {
    first_triangle[c + 1] = first_triangle[c] + static_cast<uint32_t>(chunks[c]->triangles.size());
  }
  std::vector<bool> on_outer(welded.mesh.positions.size(), false);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
    if (j - i == 1) {
      const uint32_t t = uses[i].triangle, c = welded.triangle_chunk[t];
      const ChunkMesh& m = *chunks[c];
      const Triangle& local = m.triangles[t - first_triangle[c]];
      const uint8_t mask =
          m.border[local[uses[i].corner]] & m.border[local[(uses[i].corner + 1) % 3]];
      // Legitimately open iff some chunk across a combination of those faces is absent.
      bool outer = false;
      for (int subset = 1; subset < 64 && !outer; ++subset) {
        if ((subset & mask) != subset) continue;
        glm::ivec3 k(m.key.x, m.key.y, m.key.z);
        bool valid = true;
        for (int a = 0; a < 3; ++a) {
          const bool lo = subset & (1 << (2 * a)), hi = subset & (1 << (2 * a + 1));
          if (lo && hi) valid = false;
          k[a] += hi ? 1 : (lo ? -1 : 0);
        }
        outer = valid && !covered(ChunkKey(k.x, k.y, k.z, m.key.level));
      }
      if (outer) {
        ++report.outer_open_edges;
        on_outer[uses[i].a] = on_outer[uses[i].b] = true;
      } else {
        ++report.interior_open_edges;
      }
    }
    i = j;
  }
  // Pinched vertices away from the outer boundary: fans around each vertex.
  std::vector<std::vector<uint32_t>> around(welded.mesh.positions.size());
  for (uint32_t t = 0; t < welded.mesh.triangles.size(); ++t) {
    for (uint32_t v : welded.mesh.triangles[t]) around[v].push_back(t);
  }
  for (uint32_t v = 0; v < around.size(); ++v) {
    if (on_outer[v] || around[v].empty()) continue;
    // Union triangles around v that share an edge (v, w).
    const auto& tris = around[v];
    std::vector<uint32_t> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    std::map<uint32_t, uint32_t> first_with;  // other vertex w -> a triangle index
    for (uint32_t i = 0; i < tris.size(); ++i) {
      for (uint32_t w : welded.mesh.triangles[tris[i]]) {
        if (w == v) continue;
        auto [it, inserted] = first_with.emplace(w, i);
        if (!inserted) parent[find(i)] = find(it->second);
      }
    }
    size_t fans = 0;
    for (uint32_t i = 0; i < tris.size(); ++i) fans += find(i) == i;
    if (fans > 1) ++report.interior_nonmanifold_vertices;
  }
  return report;
}

}  // namespace cave
