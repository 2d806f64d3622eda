// Topological and geometric checks of a Mesh: the "closed oriented 2-manifold, no
// T-junctions, no degenerate or duplicate triangles" contract of DESIGN.md
// (Seamlessness), and the crack check of thesis 4.2 (Fig. 4.3: a crack is a vertex on
// the interior of a neighbour's edge).
//
// Topology is by vertex index, never by position: two vertices at the same position
// are different vertices (the manifold rule splits vertices on purpose).
//
// All functions are pure: they read the mesh, keep no reference to it and may run on
// any number of threads at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/mesh/mesh.h"

namespace cave {

// One connected component: a maximal set of triangles linked through shared vertices.
struct ComponentReport {
  size_t vertices = 0;               // distinct vertices used by the component's triangles
  size_t edges = 0;                  // distinct undirected edges
  size_t triangles = 0;              // counted triangles (see MeshReport::degenerate_triangles)
  int64_t euler_characteristic = 0;  // chi = V - E + F
  bool closed = false;               // every edge is used by exactly two triangles
  bool oriented = false;             // no edge is used twice in the same direction
};

struct MeshReport {
  size_t vertices = 0;   // mesh.positions.size()
  size_t triangles = 0;  // mesh.triangles.size()

  // Triangles with an index >= vertices. They are skipped by everything below.
  size_t triangles_out_of_range = 0;
  // Two equal indices, or distinct indices whose positions have an exactly zero cross
  // product (b - a) x (c - a). Triangles with equal indices are left out of every
  // count below (their "edges" a-a mean nothing); zero-area triangles with distinct
  // indices take part normally. The rest are the "counted" triangles.
  size_t degenerate_triangles = 0;
  // Triangles whose vertex set equals that of an earlier triangle, in any order or
  // orientation (k copies of one triangle count k - 1).
  size_t duplicate_triangles = 0;
  // Vertices used by no counted triangle (harmless; not part of closed_manifold()).
  size_t unreferenced_vertices = 0;

  size_t edges = 0;               // distinct undirected edges
  size_t open_edges = 0;          // used by exactly one triangle
  size_t nonmanifold_edges = 0;   // used by three or more triangles
  size_t inconsistent_edges = 0;  // used by two triangles in the same direction
  // Vertices whose incident triangles form more than one fan (edge-connected set
  // around the vertex). An open fan (boundary vertex) is still one fan.
  size_t nonmanifold_vertices = 0;

  // Components in the order of their lowest triangle index.
  std::vector<ComponentReport> components;
  int64_t euler_characteristic = 0;  // sum over components
  // g = (2 - chi) / 2 for each closed, oriented component, in component order; a
  // component whose chi is odd or > 2 (impossible for a closed orientable surface, so
  // a sign of non-manifold vertices) is left out and counted below instead.
  std::vector<int64_t> genus;
  size_t impossible_euler_components = 0;

  // The Seamlessness contract: every edge shared by exactly two consistently oriented
  // triangles, every vertex a single fan, no degenerate, duplicate or out-of-range
  // triangles.
  bool closed_manifold() const {
    return triangles_out_of_range == 0 && degenerate_triangles == 0 && duplicate_triangles == 0 &&
           open_edges == 0 && nonmanifold_edges == 0 && inconsistent_edges == 0 &&
           nonmanifold_vertices == 0;
  }
};

// Checks the whole mesh in O(V + T) time plus small per-vertex sorts (edges are grouped
// by a counting sort on their lower vertex; no hashing, so the report never depends on
// hash order). Preconditions (asserted): fewer than 2^30 triangles.
//
// The zero-area test is exact when all coordinates are multiples of 2^-f with
// magnitude below 2^(25 - f) (e.g. lattice integers below 2^25): then every product in
// the cross product fits a double's 53 bits. Otherwise it is the floating-point cross
// product compared with zero.
MeshReport ValidateMesh(const Mesh& mesh);

// Number of (vertex, edge) pairs where a vertex position lies strictly inside an edge
// (exactly collinear, strictly between the endpoints): the cracks of thesis Fig. 4.3
// that patching (4.2) must remove. Edges are distinct undirected index pairs of the
// counted triangles (as in ValidateMesh); vertices are the distinct positions used by
// those triangles.
//
// Exact: coordinates are scaled by the smallest 2^k that makes every one an integer,
// and only the lattice points on each edge are visited (gcd steps), looked up in a hash
// set of vertex positions. Cost O(V + sum over edges of the lattice points inside).
//
// Returns std::nullopt when the answer cannot be computed exactly and cheaply: a
// coordinate is not finite, a scaled coordinate exceeds 2^52, or the edges hold more
// than 64 lattice points each on average (a smoothed mesh, whose arbitrary doubles make
// the lattice very fine; T-junctions are only meaningful before smoothing anyway).
std::optional<size_t> CountTJunctions(const Mesh& mesh);

// Signed volume by the divergence theorem, sum of a . (b x c) / 6 over the triangles
// (out-of-range triangles skipped), relative to the origin. For a closed mesh it is
// independent of the origin: positive when the front faces point outward (a solid),
// negative for a closed cave surface (front faces toward the enclosed air), where it
// is minus the air volume.
double SignedVolume(const Mesh& mesh);

// Total triangle area, sum of |(b - a) x (c - a)| / 2 (out-of-range triangles skipped).
double SurfaceArea(const Mesh& mesh);

}  // namespace cave
