#include "common/surface/laplacian_smoothing.h"

#include <algorithm>
#include <cassert>

namespace cave {

VertexAdjacency BuildAdjacency(const std::vector<Triangle>& triangles, size_t vertex_count) {
  // Each corner of a triangle adds its two edge partners to its vertex's list: counted,
  // placed, then every (short) list sorted and deduplicated in place.
  VertexAdjacency adj;
  std::vector<uint32_t> start(vertex_count + 1, 0);
  for (const Triangle& t : triangles) {
    for (uint32_t v : t) {
      assert(v < vertex_count);
      start[v + 1] += 2;
    }
  }
  for (size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> all(start.back());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const Triangle& t : triangles) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3];
      all[fill[a]++] = b;
      all[fill[b]++] = a;
    }
  }
  adj.offsets.assign(vertex_count + 1, 0);
  adj.neighbours.reserve(all.size() / 2);
  for (size_t v = 0; v < vertex_count; ++v) {
    uint32_t* first = all.data() + start[v];
    uint32_t* last = all.data() + start[v + 1];
    std::sort(first, last);
    adj.neighbours.insert(adj.neighbours.end(), first, std::unique(first, last));
    adj.offsets[v + 1] = static_cast<uint32_t>(adj.neighbours.size());
  }
  return adj;
}

void LaplacianSmooth(const VertexAdjacency& adjacency, double lambda, int iterations,
                     std::vector<glm::dvec3>* positions) {
  assert(lambda >= 0.0 && lambda <= 1.0 && iterations >= 0);
  assert(adjacency.offsets.size() == positions->size() + 1);
  std::vector<glm::dvec3> next(positions->size());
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
