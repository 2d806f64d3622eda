#include "common/mesh/mesh_validation.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <numeric>
#include <utility>

#include <glm/geometric.hpp>

namespace cave {
namespace {

enum class TriangleKind : uint8_t { kCounted, kOutOfRange, kRepeatedIndex };

bool InRange(const Triangle& tri, size_t vertex_count) {
  return tri[0] < vertex_count && tri[1] < vertex_count && tri[2] < vertex_count;
}

std::vector<TriangleKind> ClassifyTriangles(const Mesh& mesh) {
  const size_t vertex_count = mesh.positions.size();
  std::vector<TriangleKind> kinds(mesh.triangles.size(), TriangleKind::kCounted);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    if (!InRange(tri, vertex_count)) {
      kinds[t] = TriangleKind::kOutOfRange;
    } else if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      kinds[t] = TriangleKind::kRepeatedIndex;
    }
  }
  return kinds;
}

// Items grouped by a vertex index with a counting sort, each group then sorted, so equal
// items are adjacent and the order is canonical. Group v is items[begin[v], begin[v+1]).
// This beats one global sort (and any hash map) because the groups are tiny.
template <typename Item>
struct VertexBuckets {
  std::vector<uint32_t> begin;
  std::vector<Item> items;
};

// `visit(emit)` must call emit(vertex, item) for every item, identically on both calls.
template <typename Item, typename Visit>
VertexBuckets<Item> BucketByVertex(size_t vertex_count, const Visit& visit) {
  VertexBuckets<Item> buckets;
  buckets.begin.assign(vertex_count + 1, 0);
  visit([&](uint32_t v, const Item&) { ++buckets.begin[v + 1]; });
  std::partial_sum(buckets.begin.begin(), buckets.begin.end(), buckets.begin.begin());
  buckets.items.resize(buckets.begin.back());
  std::vector<uint32_t> cursor(buckets.begin.begin(), buckets.begin.end() - 1);
  visit([&](uint32_t v, const Item& item) { buckets.items[cursor[v]++] = item; });
  for (size_t v = 0; v < vertex_count; ++v) {
    std::sort(buckets.items.begin() + buckets.begin[v],
              buckets.items.begin() + buckets.begin[v + 1]);
  }
  return buckets;
}

// The directed edge tri[k] -> tri[(k + 1) % 3] of a triangle, filed under its lower vertex.
struct HalfEdge {
  uint32_t upper;   // the higher vertex index of the edge
  uint32_t corner;  // 3 * triangle + k
  auto operator<=>(const HalfEdge&) const = default;
};

uint32_t NextCorner(uint32_t corner) {
  return corner - corner % 3 + (corner % 3 + 1) % 3;
}

VertexBuckets<HalfEdge> BucketHalfEdges(const Mesh& mesh, const std::vector<TriangleKind>& kinds) {
  return BucketByVertex<HalfEdge>(mesh.positions.size(), [&](auto&& emit) {
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (kinds[t] != TriangleKind::kCounted) continue;
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        emit(std::min(a, b), HalfEdge{std::max(a, b), static_cast<uint32_t>(3 * t + k)});
      }
    }
  });
}

// Calls fn(lower, first, last) once per distinct undirected edge, [first, last) being the
// half-edges on it, in increasing (lower, upper) order.
template <typename Fn>
void ForEachEdge(const VertexBuckets<HalfEdge>& buckets, const Fn& fn) {
  for (uint32_t lower = 0; lower + 1 < buckets.begin.size(); ++lower) {
    const HalfEdge* first = buckets.items.data() + buckets.begin[lower];
    const HalfEdge* const end = buckets.items.data() + buckets.begin[lower + 1];
    while (first != end) {
      const HalfEdge* last = first;
      while (last != end && last->upper == first->upper) ++last;
      fn(lower, first, last);
      first = last;
    }
  }
}

// Union-find with path halving; the smaller index becomes the root, so the partition's
// representatives do not depend on the order of unions.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t Find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void Union(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a < b) parent_[b] = a;
    if (b < a) parent_[a] = b;
  }

 private:
  std::vector<uint32_t> parent_;
};

bool ZeroArea(const Mesh& mesh, const Triangle& tri) {
  const glm::dvec3& a = mesh.positions[tri[0]];
  return glm::cross(mesh.positions[tri[1]] - a, mesh.positions[tri[2]] - a) == glm::dvec3(0.0);
}

size_t CountDuplicates(const Mesh& mesh, const std::vector<TriangleKind>& kinds) {
  // Filed under the smallest index, keyed by the other two in increasing order.
  const auto sorted = BucketByVertex<uint64_t>(mesh.positions.size(), [&](auto&& emit) {
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (kinds[t] != TriangleKind::kCounted) continue;
      Triangle s = mesh.triangles[t];
      std::sort(s.begin(), s.end());
      emit(s[0], uint64_t{s[1]} << 32 | s[2]);
    }
  });
  size_t duplicates = 0;
  for (size_t v = 0; v + 1 < sorted.begin.size(); ++v) {
    for (uint32_t i = sorted.begin[v] + 1; i < sorted.begin[v + 1]; ++i) {
      duplicates += sorted.items[i] == sorted.items[i - 1];
    }
  }
  return duplicates;
}

struct ComponentEdgeFlags {
  bool open_or_nonmanifold = false;
  bool inconsistent = false;
};

using Lattice = std::array<int64_t, 3>;

// Number of binary digits below the point in x (0 for integers). x finite.
int FractionBits(double x) {
  if (x == 0.0) return 0;
  int exponent = 0;
  const double mantissa = std::frexp(std::fabs(x), &exponent);        // |x| = m 2^e, m in [0.5, 1)
  const auto bits = static_cast<uint64_t>(std::ldexp(mantissa, 53));  // |x| = bits 2^(e-53)
  return std::max(0, 53 - exponent - std::countr_zero(bits));
}

// Open-addressing hash set of lattice points. Only membership is ever asked, so hash
// order cannot leak into any result.
class LatticeSet {
 public:
  explicit LatticeSet(size_t expected)
      : mask_(std::bit_ceil(2 * expected + 2) - 1), slots_(mask_ + 1), used_(mask_ + 1, 0) {}

  void Insert(const Lattice& p) {
    size_t i = Slot(p);
    while (used_[i] && slots_[i] != p) i = (i + 1) & mask_;
    slots_[i] = p;
    used_[i] = 1;
  }
  bool Contains(const Lattice& p) const {
    for (size_t i = Slot(p); used_[i]; i = (i + 1) & mask_) {
      if (slots_[i] == p) return true;
    }
    return false;
  }

 private:
  size_t Slot(const Lattice& p) const {
    // Multiply-xorshift mixing (constants from splitmix64 / xxHash).
    uint64_t h = static_cast<uint64_t>(p[0]) * 0x9E3779B97F4A7C15ull ^
                 static_cast<uint64_t>(p[1]) * 0xC2B2AE3D27D4EB4Full ^
                 static_cast<uint64_t>(p[2]) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return static_cast<size_t>(h) & mask_;
  }

  size_t mask_;
  std::vector<Lattice> slots_;
  std::vector<uint8_t> used_;
};

}  // namespace

MeshReport ValidateMesh(const Mesh& mesh) {
  assert(mesh.triangles.size() < (size_t{1} << 30));
  MeshReport report;
  report.vertices = mesh.positions.size();
  report.triangles = mesh.triangles.size();
  const std::vector<TriangleKind> kinds = ClassifyTriangles(mesh);
  for (size_t t = 0; t < kinds.size(); ++t) {
    report.triangles_out_of_range += kinds[t] == TriangleKind::kOutOfRange;
    report.degenerate_triangles +=
        kinds[t] == TriangleKind::kRepeatedIndex ||
        (kinds[t] == TriangleKind::kCounted && ZeroArea(mesh, mesh.triangles[t]));
  }
  report.duplicate_triangles = CountDuplicates(mesh, kinds);

  // Components: vertices joined through triangles, numbered by their first triangle.
  constexpr uint32_t kNone = 0xffffffffu;
  DisjointSets vertex_sets(mesh.positions.size());
  for (size_t t = 0; t < kinds.size(); ++t) {
    if (kinds[t] != TriangleKind::kCounted) continue;
    vertex_sets.Union(mesh.triangles[t][0], mesh.triangles[t][1]);
    vertex_sets.Union(mesh.triangles[t][0], mesh.triangles[t][2]);
  }
  std::vector<uint32_t> component_of_root(mesh.positions.size(), kNone);
  for (size_t t = 0; t < kinds.size(); ++t) {
    if (kinds[t] != TriangleKind::kCounted) continue;
    uint32_t& id = component_of_root[vertex_sets.Find(mesh.triangles[t][0])];
    if (id == kNone) {
      id = static_cast<uint32_t>(report.components.size());
      report.components.emplace_back();
    }
    ++report.components[id].triangles;
  }
  // A vertex's root has a component exactly when some counted triangle uses the vertex.
  std::vector<uint32_t> component_of_vertex(mesh.positions.size(), kNone);
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    component_of_vertex[v] = component_of_root[vertex_sets.Find(v)];
    if (component_of_vertex[v] == kNone) {
      ++report.unreferenced_vertices;
    } else {
      ++report.components[component_of_vertex[v]].vertices;
    }
  }

  // Edges. Corners (3 * triangle + k) around one vertex are joined when their triangles
  // share an edge at that vertex; each resulting set is one fan.
  std::vector<ComponentEdgeFlags> flags(report.components.size());
  DisjointSets corner_sets(3 * mesh.triangles.size());
  const auto visit_edge = [&](uint32_t lower, const HalfEdge* first, const HalfEdge* last) {
    const auto forward = [&](const HalfEdge& h) {
      return mesh.triangles[h.corner / 3][h.corner % 3] == lower;
    };
    const size_t uses = static_cast<size_t>(last - first);
    const uint32_t id = component_of_vertex[lower];
    ++report.edges;
    ++report.components[id].edges;
    report.open_edges += uses == 1;
    report.nonmanifold_edges += uses > 2;
    flags[id].open_or_nonmanifold |= uses != 2;
    if (uses == 2 && forward(first[0]) == forward(first[1])) {
      ++report.inconsistent_edges;
      flags[id].inconsistent = true;
    }
    const auto at_lower = [&](const HalfEdge& h) {
      return forward(h) ? h.corner : NextCorner(h.corner);
    };
    const auto at_upper = [&](const HalfEdge& h) {
      return forward(h) ? NextCorner(h.corner) : h.corner;
    };
    for (const HalfEdge* h = first + 1; h != last; ++h) {
      corner_sets.Union(at_lower(*first), at_lower(*h));
      corner_sets.Union(at_upper(*first), at_upper(*h));
    }
  };
  ForEachEdge(BucketHalfEdges(mesh, kinds), visit_edge);
  std::vector<uint8_t> fans(mesh.positions.size(), 0);  // saturates at 2
  for (uint32_t t = 0; t < kinds.size(); ++t) {
    if (kinds[t] != TriangleKind::kCounted) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      if (corner_sets.Find(3 * t + k) != 3 * t + k) continue;
      uint8_t& n = fans[mesh.triangles[t][k]];
      if (n < 2 && ++n == 2) ++report.nonmanifold_vertices;
    }
  }

  for (size_t id = 0; id < report.components.size(); ++id) {
    ComponentReport& c = report.components[id];
    c.euler_characteristic = static_cast<int64_t>(c.vertices) - static_cast<int64_t>(c.edges) +
                             static_cast<int64_t>(c.triangles);
    c.closed = !flags[id].open_or_nonmanifold;
    c.oriented = !flags[id].inconsistent;
    report.euler_characteristic += c.euler_characteristic;
    if (!c.closed || !c.oriented) continue;
    if (c.euler_characteristic > 2 || c.euler_characteristic % 2 != 0) {
      ++report.impossible_euler_components;
    } else {
      report.genus.push_back((2 - c.euler_characteristic) / 2);
    }
  }
  return report;
}

std::optional<size_t> CountTJunctions(const Mesh& mesh) {
  const std::vector<TriangleKind> kinds = ClassifyTriangles(mesh);
  std::vector<uint8_t> used(mesh.positions.size(), 0);
  size_t used_count = 0;
  for (size_t t = 0; t < kinds.size(); ++t) {
    if (kinds[t] != TriangleKind::kCounted) continue;
    for (uint32_t v : mesh.triangles[t]) used_count += !std::exchange(used[v], 1);
  }

  // The coarsest lattice 2^-k holding every used coordinate.
  int k = 0;
  double max_abs = 0.0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!used[v]) continue;
    for (int axis = 0; axis < 3; ++axis) {
      const double x = mesh.positions[v][axis];
      if (!std::isfinite(x)) return std::nullopt;
      k = std::max(k, FractionBits(x));
      max_abs = std::max(max_abs, std::fabs(x));
    }
  }
  if (std::ldexp(max_abs, k) > 0x1p52) return std::nullopt;  // also catches k overflow

  std::vector<Lattice> lattice(mesh.positions.size(), Lattice{0, 0, 0});
  LatticeSet occupied(used_count);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!used[v]) continue;
    for (int axis = 0; axis < 3; ++axis) {
      lattice[v][axis] = static_cast<int64_t>(std::ldexp(mesh.positions[v][axis], k));  // exact
    }
    occupied.Insert(lattice[v]);
  }

  // Lattice points strictly inside edge (a, b): a + i (b - a) / g for 0 < i < g, where g
  // is the gcd of the coordinate differences.
  struct Walk {
    Lattice start, step;
    int64_t steps;
  };
  std::vector<Walk> walks;
  uint64_t lattice_points = 0;
  size_t edges = 0;
  const auto visit_edge = [&](uint32_t lower, const HalfEdge* first, const HalfEdge*) {
    ++edges;
    const Lattice& a = lattice[lower];
    const Lattice& b = lattice[first->upper];
    const Lattice d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const int64_t g = std::gcd(std::gcd(d[0], d[1]), d[2]);  // std::gcd takes |.|
    if (g < 2) return;
    lattice_points += static_cast<uint64_t>(g - 1);
    walks.push_back(Walk{a, Lattice{d[0] / g, d[1] / g, d[2] / g}, g});
  };
  ForEachEdge(BucketHalfEdges(mesh, kinds), visit_edge);
  if (lattice_points > std::max<uint64_t>(64 * uint64_t{edges}, uint64_t{1} << 22)) {
    return std::nullopt;
  }

  size_t junctions = 0;
  for (const Walk& w : walks) {
    for (int64_t i = 1; i < w.steps; ++i) {
      junctions += occupied.Contains(Lattice{w.start[0] + i * w.step[0], w.start[1] + i * w.step[1],
                                             w.start[2] + i * w.step[2]});
    }
  }
  return junctions;
}

double SignedVolume(const Mesh& mesh) {
  double six_volume = 0.0;
  for (const Triangle& t : mesh.triangles) {
    if (!InRange(t, mesh.positions.size())) continue;
    six_volume +=
        glm::dot(mesh.positions[t[0]], glm::cross(mesh.positions[t[1]], mesh.positions[t[2]]));
  }
  return six_volume / 6.0;
}

double SurfaceArea(const Mesh& mesh) {
  double twice_area = 0.0;
  for (const Triangle& t : mesh.triangles) {
    if (!InRange(t, mesh.positions.size())) continue;
    const glm::dvec3& a = mesh.positions[t[0]];
    twice_area += glm::length(glm::cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a));
  }
  return twice_area / 2.0;
}

}  // namespace cave
