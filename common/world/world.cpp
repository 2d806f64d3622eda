#include "common/world/world.h"

#include <atomic>
#include <cassert>
#include <cmath>
#include <mutex>
#include <utility>

#include <glm/common.hpp>

#include "common/speleothem/speleothem_field.h"
#include "common/world/cave_layout.h"
#include "common/world/primitive_index.h"

namespace cave {
namespace {

// `shape` with every length multiplied by s (s > 0). The normalised distance of every
// shape is homogeneous of degree 0 (a norm of an affine map over a length), so
// t_scaled(s * p) == t(p) up to rounding.
Shape ScaledShape(const Shape& shape, double s) {
  struct Visitor {
    double s;
    Shape operator()(const Sphere& v) const { return Sphere{v.center * s, v.radius * s}; }
    Shape operator()(const Ellipsoid& v) const { return Ellipsoid{v.center * s, v.radii * s}; }
    Shape operator()(const Box& v) const { return Box{v.center * s, v.half_extents * s}; }
    Shape operator()(const Cylinder& v) const {
      return Cylinder{v.center * s, v.axis, v.half_length * s, v.radius * s};
    }
    Shape operator()(const Capsule& v) const { return Capsule{v.a * s, v.b * s, v.radius * s}; }
  };
  return std::visit(Visitor{s}, shape);
}

// Where a primitive with `core` has its average wall, in its raw normalised distance:
// the distribution function sees t' = (t - core) / (1 - core) (world_spec.h), whose wall
// is t' = WallLevel(bias) (speleothem_field.h), i.e. t = core + (1 - core) * WallLevel.
double CoreWallLevel(double bias, double core) {
  return core + (1.0 - core) * WallLevel(bias);
}

Aabb BoundsOf(const Shape& shape) {
  Aabb b;
  ShapeBounds(shape, &b.lo, &b.hi);
  return b;
}

// The speleothem field of one chamber, in voxel-lattice units (world position /
// voxel_size): footprint and vertical range are the chamber's bounds rounded out to the
// lattice.
std::unique_ptr<SpeleothemField> ChamberField(const WorldSpec& spec, const WorldPrimitive& p) {
  Foundation foundation;
  foundation.shapes.push_back(ScaledShape(p.shape, 1.0 / spec.voxel_size));
  const Aabb b = BoundsOf(foundation.shapes.front());
  const glm::ivec3 lo(glm::floor(b.lo)), hi(glm::ceil(b.hi));
  SpeleothemParams params = *spec.speleothems;
  assert(p.seed.has_value());  // resolved (World::Build) or generated
  params.seed = *p.seed;
  return std::make_unique<SpeleothemField>(params, foundation, CoreWallLevel(spec.bias, p.core),
                                           glm::ivec2(lo.x, lo.z), glm::ivec2(hi.x, hi.z), lo.y,
                                           hi.y);
}

}  // namespace

// One slot per primitive. `ready` is the lock-free fast path: null until the field is
// built, then (release-stored after the build) the field. `once` makes the build
// single-flight: concurrent first callers block in std::call_once until the one that
// runs it has finished, and call_once's own synchronisation makes `field` visible to
// them.
struct World::LazyFields {
  struct Slot {
    std::once_flag once;
    std::atomic<const SpeleothemField*> ready{nullptr};
    std::unique_ptr<SpeleothemField> field;
  };
  explicit LazyFields(size_t n) : slots(std::make_unique<Slot[]>(n)) {}

  std::unique_ptr<Slot[]> slots;
  std::atomic<size_t> built{0};
};

World::World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

Expected<World> World::Build(const WorldSpec& spec) {
  if (Status problem = CheckWorldSpec(spec); !problem) return Unexpected(problem.error());
  World w;
  w.spec_ = ResolveDefaults(spec);
  w.primitives_ = w.spec_.primitives;
  if (spec.layout.enabled) {
    std::vector<WorldPrimitive> generated = GenerateLayout(spec.layout, spec.seed);
    w.primitives_.insert(w.primitives_.end(), generated.begin(), generated.end());
  }
  assert(!w.primitives_.empty() && w.primitives_.size() <= kMaxWorldPrimitives);

  std::vector<Aabb> boxes;
  boxes.reserve(w.primitives_.size());
  for (const WorldPrimitive& p : w.primitives_) boxes.push_back(BoundsOf(p.shape));
  w.bounds_ = boxes.front();
  for (const Aabb& b : boxes) {
    w.bounds_.lo = glm::min(w.bounds_.lo, b.lo);
    w.bounds_.hi = glm::max(w.bounds_.hi, b.hi);
  }
  // Two voxels of margin: the voxels just outside the outermost primitive are stone, and
  // a chunk covering them still finds its primitives.
  w.bounds_.lo -= glm::dvec3(2.0 * spec.voxel_size);
  w.bounds_.hi += glm::dvec3(2.0 * spec.voxel_size);
  w.index_ = std::make_unique<PrimitiveIndex>(std::move(boxes), w.bounds_);

  if (spec.spawn) {
    w.spawn_ = *spec.spawn;
  } else {
    w.spawn_ = CorePoint(w.primitives_.front().shape);
    for (const WorldPrimitive& p : w.primitives_) {
      if (p.chamber) {
        w.spawn_ = CorePoint(p.shape);
        break;
      }
    }
  }

  w.speleothems_ = std::make_unique<LazyFields>(w.primitives_.size());
  return w;
}

void World::PrimitivesNear(const Aabb& box, std::vector<uint32_t>* out) const {
  index_->Query(box, out);
}

const SpeleothemField* World::Speleothems(uint32_t i) const {
  assert(i < primitives_.size());
  if (!spec_.speleothems || !primitives_[i].chamber) return nullptr;
  LazyFields::Slot& slot = speleothems_->slots[i];
  if (const SpeleothemField* f = slot.ready.load(std::memory_order_acquire)) return f;
  std::call_once(slot.once, [&] {
    slot.field = ChamberField(spec_, primitives_[i]);
    speleothems_->built.fetch_add(1, std::memory_order_relaxed);
    slot.ready.store(slot.field.get(), std::memory_order_release);
  });
  return slot.field.get();
}

size_t World::SpeleothemFieldsBuilt() const {
  return speleothems_->built.load(std::memory_order_relaxed);
}

}  // namespace cave
