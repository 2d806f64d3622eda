#include "common/world/world_spec.h"

#include <bit>
#include <cmath>
#include <variant>

#include <glm/geometric.hpp>

#include "common/noise/prng.h"
#include "common/world/cave_layout.h"

namespace cave {
namespace {

bool InRange(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

bool IsPosition(const glm::dvec3& p) {
  return InRange(p.x, -kMaxWorldCoordinate, kMaxWorldCoordinate) &&
         InRange(p.y, -kMaxWorldCoordinate, kMaxWorldCoordinate) &&
         InRange(p.z, -kMaxWorldCoordinate, kMaxWorldCoordinate);
}

bool IsSize(double v) {
  return InRange(v, kMinPrimitiveSize, kMaxPrimitiveSize);
}
bool IsSize(const glm::dvec3& v) {
  return IsSize(v.x) && IsSize(v.y) && IsSize(v.z);
}

// Whether the shape's numbers are usable (see CheckWorldSpec).
struct ShapeCheck {
  bool operator()(const Sphere& s) const { return IsPosition(s.center) && IsSize(s.radius); }
  bool operator()(const Ellipsoid& e) const { return IsPosition(e.center) && IsSize(e.radii); }
  bool operator()(const Box& b) const { return IsPosition(b.center) && IsSize(b.half_extents); }
  bool operator()(const Cylinder& c) const {
    const bool finite_axis =
        std::isfinite(c.axis.x) && std::isfinite(c.axis.y) && std::isfinite(c.axis.z);
    return IsPosition(c.center) && finite_axis && std::abs(glm::length(c.axis) - 1.0) <= 1e-9 &&
           IsSize(c.half_length) && IsSize(c.radius);
  }
  bool operator()(const Capsule& c) const {
    return IsPosition(c.a) && IsPosition(c.b) && IsSize(c.radius);
  }
};

// Voxel columns of a footprint lo..hi (metres) rounded out to the lattice: a bound on
// the cells of the speleothem field World::Build makes for it.
double FootprintCells(double size_x, double size_z, double voxel_size) {
  return (size_x / voxel_size + 2.0) * (size_z / voxel_size + 2.0);
}

Status CheckPrimitives(const WorldSpec& spec) {
  for (size_t i = 0; i < spec.primitives.size(); ++i) {
    const WorldPrimitive& p = spec.primitives[i];
    const std::string name = "primitive " + std::to_string(i) + ": ";
    if (!std::visit(ShapeCheck{}, p.shape)) {
      return Unexpected(name +
                        "positions must be finite and within 1e6 m of the origin, radii and half "
                        "sizes in [0.01, 1e5] m, a cylinder's axis of unit length");
    }
    if (!InRange(p.core, 0.0, kMaxPrimitiveCore))
      return Unexpected(name + "core must be in [0, 0.99]");
  }
  return OkStatus();
}

Status CheckCounts(const WorldSpec& spec) {
  const bool layout = spec.layout.enabled;
  if (spec.primitives.empty() && !layout) {
    return Unexpected("the world has no primitives: add some or enable the layout");
  }
  if (spec.primitives.size() > kMaxWorldPrimitives ||
      spec.primitives.size() + (layout ? MaxLayoutPrimitives(spec.layout) : 0) >
          kMaxWorldPrimitives) {
    return Unexpected("too many primitives: at most " + std::to_string(kMaxWorldPrimitives) +
                      " counting the layout's (chambers, 6 per tunnel, 2 per shaft)");
  }
  if (!spec.speleothems) return OkStatus();
  double cells = 0.0;
  for (const WorldPrimitive& p : spec.primitives) {
    if (!p.chamber) continue;
    glm::dvec3 lo, hi;
    ShapeBounds(p.shape, &lo, &hi);
    cells += FootprintCells(hi.x - lo.x, hi.z - lo.z, spec.voxel_size);
  }
  if (layout) {
    const double d = 2.0 * spec.layout.chamber_radius_max;
    cells += static_cast<double>(spec.layout.levels) * spec.layout.chambers_per_level *
             FootprintCells(d, d, spec.voxel_size);
  }
  if (cells > static_cast<double>(kMaxSpeleothemCells)) {
    return Unexpected("speleothem footprints too large: the chambers cover up to " +
                      std::to_string(static_cast<uint64_t>(cells)) + " voxel columns, at most " +
                      std::to_string(kMaxSpeleothemCells) +
                      " (use fewer or smaller chambers or larger voxels)");
  }
  return OkStatus();
}

}  // namespace

Status CheckWorldSpec(const WorldSpec& spec) {
  if (spec.name.empty() || spec.name.size() > kMaxWorldNameLength) {
    return Unexpected("name must have 1 to " + std::to_string(kMaxWorldNameLength) + " characters");
  }
  for (char c : spec.name) {
    if (c < 0x20 || c > 0x7E) return Unexpected("name must be printable ASCII");
  }
  if (!InRange(spec.voxel_size, kMinVoxelSize, kMaxVoxelSize)) {
    return Unexpected("voxel_size must be in [0.01, 100] m");
  }
  if (spec.chunk_size < 8 || spec.chunk_size > 128 ||
      !std::has_single_bit(static_cast<unsigned>(spec.chunk_size))) {
    return Unexpected("chunk_size must be a power of two in [8, 128], got " +
                      std::to_string(spec.chunk_size));
  }
  if (spec.noise.kind != NoiseKind::kPerlin && spec.noise.kind != NoiseKind::kSimplex) {
    return Unexpected("noise kind must be perlin or simplex");
  }
  if (!InRange(spec.noise.frequency, 0.0, 1000.0) || spec.noise.frequency == 0.0) {
    return Unexpected("noise frequency must be in (0, 1000] periods per metre");
  }
  if (spec.noise.octaves < 1 || spec.noise.octaves > FractalNoise::kMaxOctaves) {
    return Unexpected("noise octaves must be between 1 and 16");
  }
  if (!InRange(spec.bias, 0.0, 1.0) || spec.bias == 0.0 || spec.bias == 1.0) {
    return Unexpected("bias must be in (0, 1)");
  }
  if (spec.cleanup_extent < 0 || spec.cleanup_extent > 64)
    return Unexpected("cleanup_extent must be 0..64");
  if (spec.smooth_iterations < 0 || spec.smooth_iterations > 16) {
    return Unexpected("smooth_iterations must be 0..16");
  }
  if (!InRange(spec.lambda, 0.0, 1.0)) return Unexpected("lambda must be in [0, 1]");
  if (spec.speleothems) {
    if (Status problem = CheckSpeleothemParams(*spec.speleothems); !problem) {
      return Prefixed("speleothems", problem);
    }
  }
  if (Status problem = CheckPrimitives(spec); !problem) return problem;
  if (Status problem = CheckLayoutSpec(spec.layout); !problem) return problem;
  if (Status problem = CheckCounts(spec); !problem) return problem;
  if (spec.spawn && !IsPosition(*spec.spawn)) {
    return Unexpected("spawn must be finite and within 1e6 m of the origin");
  }
  return OkStatus();
}

WorldSpec ResolveDefaults(WorldSpec spec) {
  if (!spec.noise.seed) spec.noise.seed = spec.seed;
  for (size_t i = 0; i < spec.primitives.size(); ++i) {
    WorldPrimitive& p = spec.primitives[i];
    if (!p.seed) p.seed = HashCombine(spec.seed, static_cast<uint64_t>(i));
  }
  if (spec.speleothems) spec.speleothems->seed = spec.seed;
  return spec;
}

}  // namespace cave
