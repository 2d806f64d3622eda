#include "common/surface/laplacian_smoothing.h"

#include <algorithm>
#include <cassert>
#include <cstddef>

namespace cave {

VertexAdjacency BuildAdjacency(const std::vector<Triangle>& triangles, size_t vertex_count) {
  AdjacencyScratch scratch;
  VertexAdjacency adj;
  BuildAdjacency(triangles, vertex_count, &scratch, &adj);
  return adj;
}

void BuildAdjacency(const std::vector<Triangle>& triangles, size_t vertex_count,
                    AdjacencyScratch* scratch, VertexAdjacency* out) {
  // Each vertex's neighbours are the edge partners t[i - 1], t[i + 1] of its corners
  // t[i]: the triangles are listed per vertex (counted, then placed), each vertex's
  // partners deduplicated with a stamp and sorted.
  VertexAdjacency& adj = *out;
  std::vector<uint32_t>& start = scratch->start;
  start.assign(vertex_count + 1, 0);
  for (const Triangle& t : triangles) {
    for (uint32_t v : t) {
      assert(v < vertex_count);
      ++start[v + 1];
    }
  }
  for (size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t>& corner = scratch->corner;  // (triangle << 2) | corner index
  corner.resize(start.back());
  std::vector<uint32_t>& fill = scratch->fill;
  fill.assign(start.begin(), start.end() - 1);
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (uint32_t i = 0; i < 3; ++i)
      corner[fill[triangles[t][i]]++] = static_cast<uint32_t>(t << 2 | i);
  }
  std::vector<uint32_t>& stamp = scratch->stamp;
  stamp.assign(vertex_count, UINT32_MAX);
  adj.offsets.assign(vertex_count + 1, 0);
  adj.neighbours.clear();
  adj.neighbours.reserve(2 * start.back());
  for (size_t v = 0; v < vertex_count; ++v) {
    const size_t first = adj.neighbours.size();
    for (uint32_t k = start[v]; k < start[v + 1]; ++k) {
      const Triangle& t = triangles[corner[k] >> 2];
      const uint32_t i = corner[k] & 3;
      for (uint32_t u : {t[(i + 2) % 3], t[(i + 1) % 3]}) {
        if (stamp[u] == v) continue;
        stamp[u] = static_cast<uint32_t>(v);
        adj.neighbours.push_back(u);
      }
    }
    std::sort(adj.neighbours.begin() + static_cast<std::ptrdiff_t>(first), adj.neighbours.end());
    adj.offsets[v + 1] = static_cast<uint32_t>(adj.neighbours.size());
  }
}

void LaplacianSmooth(const VertexAdjacency& adjacency, double lambda, int iterations,
                     std::vector<glm::dvec3>* positions) {
  std::vector<glm::dvec3> next;
  LaplacianSmooth(adjacency, lambda, iterations, positions, &next);
}

void LaplacianSmooth(const VertexAdjacency& adjacency, double lambda, int iterations,
                     std::vector<glm::dvec3>* positions, std::vector<glm::dvec3>* next_buffer) {
  assert(lambda >= 0.0 && lambda <= 1.0 && iterations >= 0);
  assert(adjacency.offsets.size() == positions->size() + 1);
  std::vector<glm::dvec3>& next = *next_buffer;
  next.resize(positions->size());
  for (int k = 0; k < iterations; ++k) {
    const std::vector<glm::dvec3>& cur = *positions;
    for (size_t v = 0; v < cur.size(); ++v) {
      const uint32_t begin = adjacency.offsets[v], end = adjacency.offsets[v + 1];
      if (begin == end) {
        next[v] = cur[v];
        continue;
      }
      glm::dvec3 sum(0.0);
      for (uint32_t i = begin; i < end; ++i) sum += cur[adjacency.neighbours[i]];
      const double n = static_cast<double>(end - begin);
      next[v] = lambda * cur[v] + (1.0 - lambda) * (sum / n);
    }
    positions->swap(next);
  }
}

}  // namespace cave
