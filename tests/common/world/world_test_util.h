// Helpers shared by the world tests (and tests/proto): a world spec or primitive as the
// bit patterns of all its numbers, so that "equal" means bit for bit.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <variant>
#include <vector>

#include "common/world/world_spec.h"

namespace cave::testing {

inline void AppendBits(double v, std::vector<uint64_t>* out) {
  out->push_back(std::bit_cast<uint64_t>(v));
}
inline void AppendBits(const glm::dvec3& v, std::vector<uint64_t>* out) {
  for (int i = 0; i < 3; ++i) AppendBits(v[i], out);
}
// Whether the seed is set, then its value (0 if unset).
inline void AppendBits(const std::optional<uint64_t>& seed, std::vector<uint64_t>* out) {
  out->push_back(seed.has_value());
  out->push_back(seed.value_or(0));
}

// Shape kind, every number of the shape, core, chamber flag and seed.
inline std::vector<uint64_t> PrimitiveBits(const WorldPrimitive& p) {
  std::vector<uint64_t> out{p.shape.index()};
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          AppendBits(s.center, &out);
          AppendBits(s.radius, &out);
        } else if constexpr (std::is_same_v<T, Ellipsoid>) {
          AppendBits(s.center, &out);
          AppendBits(s.radii, &out);
        } else if constexpr (std::is_same_v<T, Box>) {
          AppendBits(s.center, &out);
          AppendBits(s.half_extents, &out);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          AppendBits(s.center, &out);
          AppendBits(s.axis, &out);
          AppendBits(s.half_length, &out);
          AppendBits(s.radius, &out);
        } else {
          AppendBits(s.a, &out);
          AppendBits(s.b, &out);
          AppendBits(s.radius, &out);
        }
      },
      p.shape);
  AppendBits(p.core, &out);
  out.push_back(p.chamber ? 1 : 0);
  AppendBits(p.seed, &out);
  return out;
}

inline std::vector<uint64_t> PrimitivesBits(const std::vector<WorldPrimitive>& primitives) {
  std::vector<uint64_t> out{primitives.size()};
  for (const WorldPrimitive& p : primitives) {
    const std::vector<uint64_t> bits = PrimitiveBits(p);
    out.insert(out.end(), bits.begin(), bits.end());
  }
  return out;
}

// Every field of the spec; the name is compared separately.
inline std::vector<uint64_t> SpecBits(const WorldSpec& s) {
  std::vector<uint64_t> out{s.seed};
  AppendBits(s.voxel_size, &out);
  out.push_back(static_cast<uint64_t>(s.chunk_size));
  out.push_back(static_cast<uint64_t>(s.noise.kind));
  AppendBits(s.noise.seed, &out);
  AppendBits(s.noise.frequency, &out);
  out.push_back(static_cast<uint64_t>(s.noise.octaves));
  AppendBits(s.bias, &out);
  out.push_back(static_cast<uint64_t>(s.cleanup_extent));
  out.push_back(static_cast<uint64_t>(s.smooth_iterations));
  AppendBits(s.lambda, &out);
  out.push_back(s.surface_projection);
  out.push_back(s.speleothems.has_value());
  if (s.speleothems) {
    out.push_back(s.speleothems->families.size());
    for (const SpeleothemFamily& f : s.speleothems->families) {
      out.push_back(static_cast<uint64_t>(f.count));
      AppendBits(f.min_radius, &out);
      AppendBits(f.max_radius, &out);
      AppendBits(f.scale, &out);
    }
    AppendBits(s.speleothems->ratio, &out);
    out.push_back(s.speleothems->seed);
  }
  const std::vector<uint64_t> prims = PrimitivesBits(s.primitives);
  out.insert(out.end(), prims.begin(), prims.end());
  const LayoutSpec& l = s.layout;
  out.push_back(l.enabled);
  AppendBits(l.extent, &out);
  out.push_back(static_cast<uint64_t>(l.levels));
  out.push_back(static_cast<uint64_t>(l.chambers_per_level));
  for (double v : {l.chamber_radius_min, l.chamber_radius_max, l.tunnel_radius_min,
                   l.tunnel_radius_max, l.tunnel_winding}) {
    AppendBits(v, &out);
  }
  out.push_back(static_cast<uint64_t>(l.extra_connections_percent));
  out.push_back(static_cast<uint64_t>(l.shafts_per_level));
  out.push_back(s.spawn.has_value());
  if (s.spawn) AppendBits(*s.spawn, &out);
  return out;
}

}  // namespace cave::testing
