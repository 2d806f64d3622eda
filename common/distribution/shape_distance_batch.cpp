// The per-shape loops, compiled once per Highway target (foreach_target.h includes this
// file again for every target; the HWY_ONCE part builds the dispatch table). Each Distance
// below mirrors the ShapeDistance of the same type (shape_distance.h) operation for
// operation.

// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/distribution/shape_distance_batch.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>
// clang-format on

#include <algorithm>
#include <variant>

#include "common/distribution/shape_distance.h"
#include "common/distribution/shape_distance_batch.h"

HWY_BEFORE_NAMESPACE();
namespace cave {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

// glm::dot of two 3-vectors: (a.x b.x + a.y b.y) + a.z b.z.
HWY_INLINE V Dot(V ax, V ay, V az, V bx, V by, V bz) {
  return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

// std::max(a, b) is (a < b) ? b : a.
HWY_INLINE V StdMax(V a, V b) {
  return hn::IfThenElse(hn::Lt(a, b), b, a);
}

struct Lanes {
  V x, y, z;
};

HWY_INLINE V Distance(const Sphere& s, const Lanes& p) {
  const D d;
  const V dx = hn::Sub(p.x, hn::Set(d, s.center.x));
  const V dy = hn::Sub(p.y, hn::Set(d, s.center.y));
  const V dz = hn::Sub(p.z, hn::Set(d, s.center.z));
  return hn::Div(hn::Sqrt(Dot(dx, dy, dz, dx, dy, dz)), hn::Set(d, s.radius));
}

HWY_INLINE V Distance(const Ellipsoid& e, const Lanes& p) {
  const D d;
  const V qx = hn::Div(hn::Sub(p.x, hn::Set(d, e.center.x)), hn::Set(d, e.radii.x));
  const V qy = hn::Div(hn::Sub(p.y, hn::Set(d, e.center.y)), hn::Set(d, e.radii.y));
  const V qz = hn::Div(hn::Sub(p.z, hn::Set(d, e.center.z)), hn::Set(d, e.radii.z));
  return hn::Sqrt(Dot(qx, qy, qz, qx, qy, qz));
}

HWY_INLINE V Distance(const Box& b, const Lanes& p) {
  const D d;
  const V ax = hn::Div(hn::Abs(hn::Sub(p.x, hn::Set(d, b.center.x))), hn::Set(d, b.half_extents.x));
  const V ay = hn::Div(hn::Abs(hn::Sub(p.y, hn::Set(d, b.center.y))), hn::Set(d, b.half_extents.y));
  const V az = hn::Div(hn::Abs(hn::Sub(p.z, hn::Set(d, b.center.z))), hn::Set(d, b.half_extents.z));
  // std::max({x, y, z}): the first largest, by operator< from the left.
  return StdMax(StdMax(ax, ay), az);
}

HWY_INLINE V Distance(const Cylinder& c, const Lanes& p) {
  const D d;
  const V dx = hn::Sub(p.x, hn::Set(d, c.center.x));
  const V dy = hn::Sub(p.y, hn::Set(d, c.center.y));
  const V dz = hn::Sub(p.z, hn::Set(d, c.center.z));
  const V ux = hn::Set(d, c.axis.x), uy = hn::Set(d, c.axis.y), uz = hn::Set(d, c.axis.z);
  const V axial = Dot(dx, dy, dz, ux, uy, uz);
  const V ex = hn::Sub(dx, hn::Mul(axial, ux));
  const V ey = hn::Sub(dy, hn::Mul(axial, uy));
  const V ez = hn::Sub(dz, hn::Mul(axial, uz));
  const V radial = hn::Sqrt(Dot(ex, ey, ez, ex, ey, ez));
  return StdMax(hn::Div(radial, hn::Set(d, c.radius)),
                hn::Div(hn::Abs(axial), hn::Set(d, c.half_length)));
}

HWY_INLINE V Distance(const Capsule& c, const Lanes& p) {
  const D d;
  const glm::dvec3 ab = c.b - c.a;
  const double len2 = glm::dot(ab, ab);
  const V abx = hn::Set(d, ab.x), aby = hn::Set(d, ab.y), abz = hn::Set(d, ab.z);
  V s = hn::Zero(d);
  if (len2 > 0.0) {
    const V wx = hn::Sub(p.x, hn::Set(d, c.a.x));
    const V wy = hn::Sub(p.y, hn::Set(d, c.a.y));
    const V wz = hn::Sub(p.z, hn::Set(d, c.a.z));
    const V q = hn::Div(Dot(wx, wy, wz, abx, aby, abz), hn::Set(d, len2));
    // std::clamp(q, 0, 1) is (q < 0) ? 0 : (1 < q) ? 1 : q.
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
    s = hn::IfThenElse(hn::Lt(q, zero), zero, hn::IfThenElse(hn::Lt(one, q), one, q));
  }
  const V ex = hn::Sub(p.x, hn::Add(hn::Set(d, c.a.x), hn::Mul(s, abx)));
  const V ey = hn::Sub(p.y, hn::Add(hn::Set(d, c.a.y), hn::Mul(s, aby)));
  const V ez = hn::Sub(p.z, hn::Add(hn::Set(d, c.a.z), hn::Mul(s, abz)));
  return hn::Div(hn::Sqrt(Dot(ex, ey, ez, ex, ey, ez)), hn::Set(d, c.radius));
}

template <class S>
void LowerLoop(const S& shape, double core, double bound, const glm::dvec3& box_lo,
               const glm::dvec3& box_hi, const ShapePoints& pts, size_t n, double* t) {
  const D d;
  const size_t lanes = hn::Lanes(d);
  const V vcore = hn::Set(d, core), vspan = hn::Set(d, 1.0 - core), zero = hn::Zero(d);
  const V vbound = hn::Set(d, bound);
  const V blx = hn::Set(d, box_lo.x), bly = hn::Set(d, box_lo.y), blz = hn::Set(d, box_lo.z);
  const V bhx = hn::Set(d, box_hi.x), bhy = hn::Set(d, box_hi.y), bhz = hn::Set(d, box_hi.z);
  const auto step = [&](size_t i, const double* x, const double* y, const double* z,
                        const double* lx, const double* ly, const double* lz, const double* hx,
                        const double* hy, const double* hz, double* tt) {
    const V vt = hn::LoadU(d, tt + i);
    // Aabb::Intersects of the primitive's box with the point's cube.
    auto active = hn::And(hn::Lt(vbound, vt), hn::Le(blx, hn::LoadU(d, hx + i)));
    active = hn::And(active, hn::Le(hn::LoadU(d, lx + i), bhx));
    active = hn::And(active, hn::Le(bly, hn::LoadU(d, hy + i)));
    active = hn::And(active, hn::Le(hn::LoadU(d, ly + i), bhy));
    active = hn::And(active, hn::Le(blz, hn::LoadU(d, hz + i)));
    active = hn::And(active, hn::Le(hn::LoadU(d, lz + i), bhz));
    if (hn::AllFalse(d, active)) return;
    const Lanes p{hn::LoadU(d, x + i), hn::LoadU(d, y + i), hn::LoadU(d, z + i)};
    // RemapDistance: std::max(0.0, dist - core) / (1 - core); then std::min(t, r).
    const V shifted = hn::Sub(Distance(shape, p), vcore);
    const V r = hn::Div(hn::IfThenElse(hn::Lt(zero, shifted), shifted, zero), vspan);
    const V lowered = hn::IfThenElse(hn::Lt(r, vt), r, vt);
    hn::StoreU(hn::IfThenElse(active, lowered, vt), d, tt + i);
  };
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    step(i, pts.x, pts.y, pts.z, pts.lo_x, pts.lo_y, pts.lo_z, pts.hi_x, pts.hi_y, pts.hi_z, t);
  }
  if (i == n) return;
  // The tail through padded copies: padding lanes have t = bound (never active).
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
  HWY_ALIGN double b[10][kMaxLanes] = {};
  const double* src[10] = {pts.x,    pts.y,    pts.z,    pts.lo_x, pts.lo_y,
                           pts.lo_z, pts.hi_x, pts.hi_y, pts.hi_z, t};
  const size_t rest = n - i;
  for (int a = 0; a < 10; ++a) std::copy(src[a] + i, src[a] + n, b[a]);
  std::fill(b[9] + rest, b[9] + lanes, bound);
  step(0, b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9]);
  std::copy(b[9], b[9] + rest, t + i);
}

}  // namespace

void LowerToShapeKernel(const Shape& shape, double core, double bound, const glm::dvec3& box_lo,
                        const glm::dvec3& box_hi, const ShapePoints& points, size_t n, double* t) {
  std::visit([&](const auto& s) { LowerLoop(s, core, bound, box_lo, box_hi, points, n, t); },
             shape);
}

}  // namespace HWY_NAMESPACE
}  // namespace cave
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cave {

HWY_EXPORT(LowerToShapeKernel);

void LowerToShape(const Shape& shape, double core, double bound, const glm::dvec3& box_lo,
                  const glm::dvec3& box_hi, const ShapePoints& points, size_t n, double* t) {
  HWY_DYNAMIC_DISPATCH(LowerToShapeKernel)(shape, core, bound, box_lo, box_hi, points, n, t);
}

}  // namespace cave
#endif  // HWY_ONCE
