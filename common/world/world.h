// A world compiled from its spec: all primitives (explicit and generated), the spatial
// index that finds them, the speleothem fields of the chambers, bounds and spawn.
//
// Built once per process (cheap: milliseconds for the default world) and then shared
// read-only: every const method is safe to call from any number of threads.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/distribution/shape.h"
#include "common/world/world_spec.h"

namespace cave {

class PrimitiveIndex;
class SpeleothemField;

struct Aabb {
  glm::dvec3 lo{0.0}, hi{0.0};
  bool Intersects(const Aabb& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y &&
           lo.z <= o.hi.z && o.lo.z <= hi.z;
  }
};

class World {
 public:
  // Compiles `spec`; std::nullopt with *error if CheckWorldSpec fails.
  static std::optional<World> Build(const WorldSpec& spec, std::string* error);

  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  ~World();

  const WorldSpec& spec() const { return spec_; }
  // Explicit primitives first, then generated ones, in a fixed order.
  const std::vector<WorldPrimitive>& primitives() const { return primitives_; }
  // Union of the primitives' bounds (metres); outside it everything is stone.
  const Aabb& bounds() const { return bounds_; }
  glm::dvec3 spawn() const { return spawn_; }

  // Indices into primitives() of every primitive whose bounds meet `box`, ascending.
  // Cost grows with the primitives near the box, not with the world.
  void PrimitivesNear(const Aabb& box, std::vector<uint32_t>* out) const;

  // The speleothem field of primitive i (a chamber), or nullptr (not a chamber, or the
  // spec has no speleothems). It works in voxel-lattice units: pass it world position /
  // voxel_size. Its wall follows the chamber's own shape with the chamber's core.
  // Precondition (asserted): i < primitives().size().
  const SpeleothemField* Speleothems(uint32_t i) const;

 private:
  World() = default;

  WorldSpec spec_;
  std::vector<WorldPrimitive> primitives_;
  Aabb bounds_;
  glm::dvec3 spawn_{0.0};
  std::unique_ptr<PrimitiveIndex> index_;
  std::vector<std::unique_ptr<SpeleothemField>> speleothems_;  // per primitive, may be null
};

}  // namespace cave
