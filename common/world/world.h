// A world compiled from its spec: all primitives (explicit and generated), the spatial
// index that finds them, the speleothem fields of the chambers, bounds and spawn.
//
// Built once per process and then shared: every const method is safe to call from any
// number of threads. Build() is cheap (about a millisecond for the default world): it
// generates the layout and indexes it. The speleothem fields, which cost about a
// millisecond per chamber, are built lazily, each on the first Speleothems(i) call for
// its chamber, and kept for the life of the world (see Speleothems()).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/base/expected.h"
#include "common/distribution/shape.h"
#include "common/world/world_spec.h"

namespace cave {

class PrimitiveIndex;
class SpeleothemField;

struct Aabb {
  glm::dvec3 lo{0.0}, hi{0.0};
  bool Intersects(const Aabb& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y && lo.z <= o.hi.z &&
           o.lo.z <= hi.z;
  }
};

class World {
 public:
  // Compiles ResolveDefaults(spec); if CheckWorldSpec fails, its failure.
  static Expected<World> Build(const WorldSpec& spec);

  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  ~World();

  // The spec, resolved: every optional seed is set.
  const WorldSpec& spec() const { return spec_; }
  // Explicit primitives first, then generated ones, in a fixed order; every one has a
  // seed.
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
  //
  // The field is built on the first call for i and owned by the world; the pointer stays
  // valid for the world's life (and across a move of the world). Thread safety: any
  // number of threads may call at once; threads that ask for the same field first wait
  // while one of them builds it (each field is built once). Once built, a call costs one
  // atomic acquire load, no lock. The field depends only on the spec and i, so when it
  // is built cannot change any result.
  const SpeleothemField* Speleothems(uint32_t i) const;

  // How many speleothem fields have been built so far (for tests and statistics).
  size_t SpeleothemFieldsBuilt() const;

 private:
  struct LazyFields;

  World();

  WorldSpec spec_;
  std::vector<WorldPrimitive> primitives_;
  Aabb bounds_;
  glm::dvec3 spawn_{0.0};
  std::unique_ptr<PrimitiveIndex> index_;
  // Per-primitive slots of the lazily built fields; on the heap because a slot holds a
  // std::once_flag, which cannot move.
  std::unique_ptr<LazyFields> speleothems_;
};

}  // namespace cave
