#include "common/world/cave_layout.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <utility>

#include <glm/geometric.hpp>

#include "common/noise/prng.h"

namespace cave {
namespace {

constexpr int kMinTunnelSegments = 3, kMaxTunnelSegments = 6;
constexpr int kLoopNeighbours = 4;  // loops are drawn from the 4-nearest-neighbour pairs
constexpr int kMaxGridCells = 256;  // per axis of the placement grid

// The purposes of the Prng streams of one level.
enum class Stream : uint64_t { kChambers = 1, kTunnels = 2, kShafts = 3 };

Prng StreamRng(uint64_t seed, int level, Stream stream) {
  const uint64_t base = HashCombine(seed, kLayoutSalt);
  return Prng(
      HashCombine(HashCombine(base, static_cast<uint64_t>(level)), static_cast<uint64_t>(stream)));
}

bool InRange(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

// The vertical band of one level and the extent's horizontal half sizes.
struct LevelFrame {
  double y_lo, y_hi;
  double half_x, half_z;
};

LevelFrame Frame(const LayoutSpec& layout, int level) {
  const double band = layout.extent.y / layout.levels;
  const double top = 0.5 * layout.extent.y;
  return {top - (level + 1) * band, top - level * band, 0.5 * layout.extent.x,
          0.5 * layout.extent.z};
}

struct Chamber {
  glm::dvec3 centre;
  glm::dvec3 half;  // half size of the bounds
  Shape shape;
};

// A uniform grid over the level's x/z extent with cells at least `min_cell` wide, so
// that chambers closer than min_cell on both axes sit in adjacent cells.
class PlacementGrid {
 public:
  PlacementGrid(const LevelFrame& frame, double min_cell)
      : lo_x_(-frame.half_x), lo_z_(-frame.half_z) {
    nx_ = std::clamp(static_cast<int>(std::floor(2.0 * frame.half_x / min_cell)), 1, kMaxGridCells);
    nz_ = std::clamp(static_cast<int>(std::floor(2.0 * frame.half_z / min_cell)), 1, kMaxGridCells);
    cell_x_ = 2.0 * frame.half_x / nx_;
    cell_z_ = 2.0 * frame.half_z / nz_;
    cells_.resize(static_cast<size_t>(nx_) * nz_);
  }

  void Insert(uint32_t id, const glm::dvec3& p) { cells_[Cell(Ix(p.x), Iz(p.z))].push_back(id); }

  // Calls f(id) for every id inserted in the 3 x 3 cells around p.
  template <typename F>
  void ForNear(const glm::dvec3& p, F&& f) const {
    const int ix = Ix(p.x), iz = Iz(p.z);
    for (int z = std::max(0, iz - 1); z <= std::min(nz_ - 1, iz + 1); ++z) {
      for (int x = std::max(0, ix - 1); x <= std::min(nx_ - 1, ix + 1); ++x) {
        for (uint32_t id : cells_[Cell(x, z)]) f(id);
      }
    }
  }

 private:
  int Ix(double x) const { return std::clamp(static_cast<int>((x - lo_x_) / cell_x_), 0, nx_ - 1); }
  int Iz(double z) const { return std::clamp(static_cast<int>((z - lo_z_) / cell_z_), 0, nz_ - 1); }
  size_t Cell(int x, int z) const { return static_cast<size_t>(z) * nx_ + x; }

  double lo_x_, lo_z_, cell_x_ = 1.0, cell_z_ = 1.0;
  int nx_ = 1, nz_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
};

// One candidate chamber. Every attempt draws the same seven numbers, whatever the kind,
// so the stream advances by a fixed amount per attempt.
Chamber DrawChamber(const LayoutSpec& layout, const LevelFrame& frame, Prng& rng) {
  const uint64_t kind = rng.Below(3);
  const double r = layout.chamber_radius_min +
                   rng.Uniform01() * (layout.chamber_radius_max - layout.chamber_radius_min);
  const double a = rng.Uniform01(), b = rng.Uniform01();
  const bool swap_xz = rng.Uniform01() < 0.5;
  const double ux = rng.Uniform01(), uz = rng.Uniform01(), uy = rng.Uniform01();

  Chamber c;
  const auto vertical = [&](double lo, double span) {
    return std::clamp(r * (lo + span * a), layout.tunnel_radius_max, r);
  };
  if (kind == 0) {
    c.half = glm::dvec3(r);
  } else {
    c.half =
        glm::dvec3(r, kind == 1 ? vertical(0.5, 0.3) : vertical(0.4, 0.3), r * (0.6 + 0.4 * b));
    if (swap_xz) std::swap(c.half.x, c.half.z);
  }
  // Anywhere the bounds fit: horizontally in the extent, vertically in the middle half of
  // the band's free space, so levels stay apart.
  const double band_mid = 0.5 * (frame.y_lo + frame.y_hi);
  const double slack = 0.5 * (frame.y_hi - frame.y_lo) - c.half.y;
  c.centre = glm::dvec3(-frame.half_x + c.half.x + ux * 2.0 * (frame.half_x - c.half.x),
                        band_mid + (2.0 * uy - 1.0) * 0.5 * slack,
                        -frame.half_z + c.half.z + uz * 2.0 * (frame.half_z - c.half.z));
  if (kind == 0) {
    c.shape = Sphere{c.centre, r};
  } else if (kind == 1) {
    c.shape = Ellipsoid{c.centre, c.half};
  } else {
    c.shape = Box{c.centre, c.half};
  }
  return c;
}

std::vector<Chamber> PlaceChambers(const LayoutSpec& layout, const LevelFrame& frame, Prng& rng) {
  const double gap = layout.chamber_radius_min;
  PlacementGrid grid(frame, 2.0 * layout.chamber_radius_max + gap);
  std::vector<Chamber> chambers;
  for (int k = 0; k < layout.chambers_per_level; ++k) {
    for (int attempt = 0; attempt < kPlacementAttempts; ++attempt) {
      const Chamber c = DrawChamber(layout, frame, rng);
      bool free = true;
      grid.ForNear(c.centre, [&](uint32_t j) {
        const Chamber& o = chambers[j];
        free = free && !(std::abs(c.centre.x - o.centre.x) < c.half.x + o.half.x + gap &&
                         std::abs(c.centre.z - o.centre.z) < c.half.z + o.half.z + gap);
      });
      if (free) {
        grid.Insert(static_cast<uint32_t>(chambers.size()), c.centre);
        chambers.push_back(c);
        break;
      }
    }
  }
  return chambers;
}

using Edge = std::pair<uint32_t, uint32_t>;  // (lower index, higher index)

double Distance2(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = a - b;
  return glm::dot(d, d);
}

// Prim's algorithm on the complete graph: O(n^2), exact, ties to the lowest index.
std::vector<Edge> SpanningTree(const std::vector<Chamber>& c) {
  const size_t n = c.size();
  std::vector<Edge> tree;
  if (n < 2) return tree;
  std::vector<bool> in_tree(n, false);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> parent(n, 0);
  size_t current = 0;
  in_tree[0] = true;
  for (size_t step = 1; step < n; ++step) {
    size_t next = n;
    for (size_t j = 0; j < n; ++j) {
      if (in_tree[j]) continue;
      const double d = Distance2(c[current].centre, c[j].centre);
      if (d < best[j]) {
        best[j] = d;
        parent[j] = static_cast<uint32_t>(current);
      }
      if (next == n || best[j] < best[next]) next = j;
    }
    in_tree[next] = true;
    tree.emplace_back(std::min<uint32_t>(parent[next], next),
                      std::max<uint32_t>(parent[next], next));
    current = next;
  }
  return tree;
}

// Pairs of k-nearest neighbours (by centre distance, ties to the lower index) that are
// not tree edges, sorted and unique.
std::vector<Edge> LoopCandidates(const std::vector<Chamber>& c, std::vector<Edge> tree) {
  const size_t n = c.size();
  std::vector<Edge> pairs;
  for (size_t i = 0; i < n; ++i) {
    std::array<std::pair<double, uint32_t>, kLoopNeighbours> nearest;
    nearest.fill({std::numeric_limits<double>::infinity(), 0});
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      std::pair<double, uint32_t> e{Distance2(c[i].centre, c[j].centre), static_cast<uint32_t>(j)};
      for (auto& slot : nearest) {
        if (e < slot) std::swap(e, slot);
      }
    }
    for (const auto& [d, j] : nearest) {
      if (std::isfinite(d)) pairs.emplace_back(std::min<uint32_t>(i, j), std::max<uint32_t>(i, j));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::sort(tree.begin(), tree.end());
  std::vector<Edge> loops;
  std::set_difference(pairs.begin(), pairs.end(), tree.begin(), tree.end(),
                      std::back_inserter(loops));
  return loops;
}

size_t LoopCount(size_t chambers, int percent) {
  return chambers == 0 ? 0 : (chambers - 1) * static_cast<size_t>(percent) / 100;
}

void AddCapsule(const glm::dvec3& a, const glm::dvec3& b, double radius,
                std::vector<WorldPrimitive>* out) {
  out->push_back({Capsule{a, b, radius}, kTunnelCore, false, 0});
}

// A winding chain of capsules from a to b, kept inside the level's band and the extent.
void AddTunnel(const LayoutSpec& layout, const LevelFrame& frame, const glm::dvec3& a,
               const glm::dvec3& b, Prng& rng, std::vector<WorldPrimitive>* out) {
  const double radius = layout.tunnel_radius_min +
                        rng.Uniform01() * (layout.tunnel_radius_max - layout.tunnel_radius_min);
  const int segments =
      kMinTunnelSegments + static_cast<int>(rng.Below(kMaxTunnelSegments - kMinTunnelSegments + 1));
  const glm::dvec3 d = b - a;
  const double length = glm::length(d);
  // Chambers on a level are apart horizontally (their grown bounds never meet), so the
  // horizontal direction is defined.
  const glm::dvec3 side = glm::normalize(glm::dvec3(-d.z, 0.0, d.x));
  glm::dvec3 previous = a;
  for (int i = 1; i <= segments; ++i) {
    glm::dvec3 p = b;
    if (i < segments) {
      const double f = static_cast<double>(i) / segments;
      const double lateral = (2.0 * rng.Uniform01() - 1.0) * layout.tunnel_winding * length *
                             std::sin(std::numbers::pi * f);
      const double lift = (2.0 * rng.Uniform01() - 1.0) * radius;
      p = a + f * d + lateral * side + glm::dvec3(0.0, lift, 0.0);
      p.x = std::clamp(p.x, -frame.half_x + radius, frame.half_x - radius);
      p.z = std::clamp(p.z, -frame.half_z + radius, frame.half_z - radius);
      p.y = std::clamp(p.y, frame.y_lo + radius, frame.y_hi - radius);
    }
    AddCapsule(previous, p, radius, out);
    previous = p;
  }
}

void AddTunnels(const LayoutSpec& layout, const LevelFrame& frame,
                const std::vector<Chamber>& chambers, Prng& rng, std::vector<WorldPrimitive>* out) {
  std::vector<Edge> edges = SpanningTree(chambers);
  std::vector<Edge> loops = LoopCandidates(chambers, edges);
  const size_t count =
      std::min(loops.size(), LoopCount(chambers.size(), layout.extra_connections_percent));
  for (size_t i = 0; i < count; ++i) {  // partial Fisher-Yates: a uniform sample
    std::swap(loops[i], loops[i + rng.Below(loops.size() - i)]);
  }
  edges.insert(edges.end(), loops.begin(), loops.begin() + static_cast<std::ptrdiff_t>(count));
  for (const auto& [i, j] : edges)
    AddTunnel(layout, frame, chambers[i].centre, chambers[j].centre, rng, out);
}

void AddShafts(const LayoutSpec& layout, const std::vector<Chamber>& upper,
               const std::vector<Chamber>& lower, Prng& rng, std::vector<WorldPrimitive>* out) {
  if (upper.empty() || lower.empty()) return;
  // Each upper chamber's horizontally nearest lower chamber, closest pairs first.
  std::vector<std::pair<double, Edge>> pairs;
  for (size_t i = 0; i < upper.size(); ++i) {
    std::pair<double, uint32_t> nearest{std::numeric_limits<double>::infinity(), 0};
    for (size_t j = 0; j < lower.size(); ++j) {
      const glm::dvec3 d = upper[i].centre - lower[j].centre;
      nearest = std::min(nearest, {d.x * d.x + d.z * d.z, static_cast<uint32_t>(j)});
    }
    pairs.push_back({nearest.first, {static_cast<uint32_t>(i), nearest.second}});
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> lower_used(lower.size(), false);
  int made = 0;
  for (const auto& [d2, edge] : pairs) {
    if (made == layout.shafts_per_level) break;
    if (lower_used[edge.second]) continue;
    lower_used[edge.second] = true;
    ++made;
    const glm::dvec3 top = upper[edge.first].centre, bottom = lower[edge.second].centre;
    const double radius = layout.tunnel_radius_min +
                          rng.Uniform01() * (layout.tunnel_radius_max - layout.tunnel_radius_min);
    const glm::dvec3 foot(top.x, bottom.y, top.z);
    AddCapsule(top, foot, radius, out);
    AddCapsule(foot, bottom, radius, out);
  }
}

}  // namespace

Status CheckLayoutSpec(const LayoutSpec& l) {
  for (int axis = 0; axis < 3; ++axis) {
    if (!InRange(l.extent[axis], 1.0, 2e6))
      return Unexpected("layout extent must be finite, 1 to 2e6 m per axis");
  }
  if (l.levels < 1 || l.levels > kMaxLayoutLevels) {
    return Unexpected("layout levels must be between 1 and " + std::to_string(kMaxLayoutLevels));
  }
  if (l.chambers_per_level < 1 || l.chambers_per_level > kMaxChambersPerLevel) {
    return Unexpected("layout chambers_per_level must be between 1 and " +
                      std::to_string(kMaxChambersPerLevel));
  }
  if (!InRange(l.chamber_radius_min, 0.01, 1e5) ||
      !InRange(l.chamber_radius_max, l.chamber_radius_min, 1e5)) {
    return Unexpected("layout chamber radii must satisfy 0.01 <= min <= max <= 1e5 m");
  }
  if (!InRange(l.tunnel_radius_min, 0.01, 1e5) ||
      !InRange(l.tunnel_radius_max, l.tunnel_radius_min, 0.5 * l.chamber_radius_min)) {
    return Unexpected(
        "layout tunnel radii must satisfy 0.01 <= min <= max <= chamber_radius_min / 2");
  }
  const double diameter = 2.0 * l.chamber_radius_max;
  if (diameter > l.extent.x || diameter > l.extent.z || diameter > l.extent.y / l.levels) {
    return Unexpected(
        "layout extent too small: every chamber (2 * chamber_radius_max across) must fit "
        "horizontally and within one level's height (extent.y / levels)");
  }
  if (!InRange(l.tunnel_winding, 0.0, 2.0))
    return Unexpected("layout tunnel_winding must be in [0, 2]");
  if (l.extra_connections_percent < 0 || l.extra_connections_percent > 100) {
    return Unexpected("layout extra_connections_percent must be in [0, 100]");
  }
  if (l.shafts_per_level < 0 || l.shafts_per_level > l.chambers_per_level) {
    return Unexpected("layout shafts_per_level must be in [0, chambers_per_level]");
  }
  return OkStatus();
}

size_t MaxLayoutPrimitives(const LayoutSpec& l) {
  const size_t levels = static_cast<size_t>(l.levels);
  const size_t n = static_cast<size_t>(l.chambers_per_level);
  const size_t tunnels = (n - 1) + LoopCount(n, l.extra_connections_percent);
  return levels * (n + tunnels * kMaxTunnelSegments) +
         (levels - 1) * 2 * static_cast<size_t>(l.shafts_per_level);
}

std::vector<WorldPrimitive> GenerateLayout(const LayoutSpec& layout, uint64_t seed) {
  assert(CheckLayoutSpec(layout));
  std::vector<std::vector<Chamber>> levels;
  std::vector<WorldPrimitive> out;
  for (int l = 0; l < layout.levels; ++l) {
    Prng rng = StreamRng(seed, l, Stream::kChambers);
    levels.push_back(PlaceChambers(layout, Frame(layout, l), rng));
    for (const Chamber& c : levels.back()) out.push_back({c.shape, kChamberCore, true, 0});
  }
  for (int l = 0; l < layout.levels; ++l) {
    Prng rng = StreamRng(seed, l, Stream::kTunnels);
    AddTunnels(layout, Frame(layout, l), levels[l], rng, &out);
  }
  for (int l = 0; l + 1 < layout.levels; ++l) {
    Prng rng = StreamRng(seed, l, Stream::kShafts);
    AddShafts(layout, levels[l], levels[l + 1], rng, &out);
  }
  const uint64_t base = HashCombine(seed, kLayoutSeedSalt);
  for (size_t i = 0; i < out.size(); ++i) out[i].seed = HashCombine(base, i);
  assert(out.size() <= MaxLayoutPrimitives(layout));
  return out;
}

}  // namespace cave
