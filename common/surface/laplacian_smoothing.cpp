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
  // t[i]: the partners are written straight into per-vertex buckets (counted, then
  // placed, in one pass over the triangles), and each bucket is sorted and
  // deduplicated into the output. The result is a sorted set per vertex, so it does not
  // depend on how it is gathered; one streaming pass over the triangles replaces the
  // earlier per-vertex gathering through a triangle list and a stamp array (random
  // reads that made this a large share of the smoothing phase).
  VertexAdjacency& adj = *out;
  std::vector<uint32_t>& start = scratch->start;
  start.assign(vertex_count + 1, 0);
  for (const Triangle& t : triangles) {
    for (uint32_t v : t) {
      assert(v < vertex_count);
      start[v + 1] += 2;
    }
  }
  for (size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t>& partner = scratch->partner;
  partner.resize(start.back());
  std::vector<uint32_t>& fill = scratch->fill;
  fill.assign(start.begin(), start.end() - 1);
  for (const Triangle& t : triangles) {
    for (uint32_t i = 0; i < 3; ++i) {
      uint32_t* at = partner.data() + fill[t[i]];
      fill[t[i]] += 2;
      at[0] = t[(i + 2) % 3];
      at[1] = t[(i + 1) % 3];
    }
  }
  adj.offsets.resize(vertex_count + 1);
  adj.offsets[0] = 0;
  adj.neighbours.resize(start.back());
  uint32_t* const dst = adj.neighbours.data();
  uint32_t written = 0;
  for (size_t v = 0; v < vertex_count; ++v) {
    uint32_t* const b = partner.data() + start[v];
    uint32_t* const e = partner.data() + start[v + 1];
    if (e - b <= 32) {
      // Insertion sort: buckets hold about a dozen partners (each twice).
      for (uint32_t* i = b + 1; i < e; ++i) {
        const uint32_t x = *i;
        uint32_t* j = i;
        for (; j > b && *(j - 1) > x; --j) *j = *(j - 1);
        *j = x;
      }
    } else {
      std::sort(b, e);
    }
    for (uint32_t* i = b; i < e; ++i) {
      if (i == b || *i != *(i - 1)) dst[written++] = *i;
    }
    adj.offsets[v + 1] = written;
  }
  adj.neighbours.resize(written);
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
