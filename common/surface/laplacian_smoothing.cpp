#include "common/surface/laplacian_smoothing.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace cave {

VertexAdjacency BuildAdjacency(const std::vector<Triangle>& triangles, size_t vertex_count) {
  // Directed pairs both ways, sorted: each vertex's neighbours become a sorted run.
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(6 * triangles.size());
  for (const Triangle& t : triangles) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3];
      pairs.emplace_back(a, b);
      pairs.emplace_back(b, a);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  VertexAdjacency adj;
  adj.offsets.assign(vertex_count + 1, 0);
  adj.neighbours.reserve(pairs.size());
  for (const auto& [a, b] : pairs) {
    assert(a < vertex_count && b < vertex_count);
    ++adj.offsets[a + 1];
    adj.neighbours.push_back(b);
  }
  for (size_t v = 0; v < vertex_count; ++v) adj.offsets[v + 1] += adj.offsets[v];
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
