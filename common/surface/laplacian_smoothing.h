// Laplacian smoothing of thesis 4.1, eq. 4.1:
//
//   v' = lambda * v + (1 - lambda) / n * sum_i v_i,   0 <= lambda <= 1,
//
// over the n mesh neighbours v_i of v (vertices sharing an edge with it, Fig. 4.2),
// repeated K times, each pass reading only the previous pass's positions. lambda is the
// share the vertex keeps (the thesis: 1 leaves it in place, 0 moves it to the average).
//
// Neighbours are summed in ascending vertex index, which for a LatticeMesh is lattice-key
// order, so a vertex with the same neighbourhood gets the same bits wherever it is
// computed (the chunk-border rule of DESIGN.md).
//
// Thread safety: pure functions over caller-owned data.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/mesh/mesh.h"

namespace cave {

// Compressed adjacency: the neighbours of vertex v are
// neighbours[offsets[v] .. offsets[v + 1]), sorted ascending, without duplicates.
struct VertexAdjacency {
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> neighbours;
};

VertexAdjacency BuildAdjacency(const std::vector<Triangle>& triangles, size_t vertex_count);

// Working buffers of BuildAdjacency for a caller that builds many (one per thread);
// contents meaningless between calls.
struct AdjacencyScratch {
  std::vector<uint32_t> start, partner, fill;
};

// The same adjacency into *out (its storage reused), with `scratch`'s buffers.
void BuildAdjacency(const std::vector<Triangle>& triangles, size_t vertex_count,
                    AdjacencyScratch* scratch, VertexAdjacency* out);

// Smooths *positions in place. Vertices without neighbours stay put.
// Precondition (asserted): 0 <= lambda <= 1, iterations >= 0,
// adjacency.offsets.size() == positions->size() + 1.
void LaplacianSmooth(const VertexAdjacency& adjacency, double lambda, int iterations,
                     std::vector<glm::dvec3>* positions);

// The same with a caller-kept buffer for the next pass's positions (contents meaningless
// between calls; a distinct vector from *positions).
void LaplacianSmooth(const VertexAdjacency& adjacency, double lambda, int iterations,
                     std::vector<glm::dvec3>* positions, std::vector<glm::dvec3>* next_buffer);

}  // namespace cave
