// The batch kernel, compiled once per Highway target: foreach_target.h includes this
// file again for every target with HWY_NAMESPACE set to that target's namespace, and
// the HWY_ONCE part at the end builds the dispatch tables and the public class.
//
// Every function below mirrors one scalar function; comments name it and every
// deviation in the way a value is obtained (never in the arithmetic on doubles).

// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/noise/noise_batch.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>
// clang-format on

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "common/noise/noise_batch.h"

HWY_BEFORE_NAMESPACE();
namespace cave {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using M = hn::Mask<D>;

// std::clamp(v, lo, hi) is (v < lo) ? lo : (hi < v) ? hi : v; Min/Max would differ from
// it for a zero of the other sign, so the comparisons are spelled out.
HWY_INLINE V Clamp(V v, double lo, double hi) {
  const D d;
  const V vlo = hn::Set(d, lo);
  const V vhi = hn::Set(d, hi);
  return hn::IfThenElse(hn::Lt(v, vlo), vlo, hn::IfThenElse(hn::Lt(vhi, v), vhi, v));
}

// std::clamp(v, -1.0, 1.0) for a non-NaN v as Min(Max(v, -1), 1): with bounds that are
// not zero, Max and Min only differ from the comparisons when v equals a bound, and then
// both return that same value.
HWY_INLINE V ClampUnit(V v) {
  const D d;
  return hn::Min(hn::Max(v, hn::Set(d, -1.0)), hn::Set(d, 1.0));
}

// FloorToInt64 (lattice_hash.h) and its "& 255", for |q| < 2^51. *floor is
// static_cast<double>(FloorToInt64(q)): the same integer (the rounding instruction and
// truncate-and-correct agree on every double). The one double where they could differ
// is the sign of floor(-0.0), and q is never -0.0 here: the Perlin argument is
// p * f + offset with offset >= +0, and x + (+0) is +0 for x = -0; the simplex one is
// that plus s, and a sum is -0 only if both terms are. The wrap adds 1.5 * 2^52: for an
// integer f with |f| <= 2^51 the sum lies in [2^52, 2^53], where doubles are the
// integers, so it is exact and its low mantissa bits hold f + 2^51, whose low 8 bits are
// f & 255 (two's complement wrap, 2^51 being a multiple of 256).
HWY_INLINE void FloorAndWrap(V q, V* floor, VI* wrapped) {
  const D d;
  const DI di;
  *floor = hn::Floor(q);
  *wrapped = hn::And(hn::BitCast(di, hn::Add(*floor, hn::Set(d, 0x1.8p52))), hn::Set(di, 255));
}

// Both noises' Grad: kEdgeGradients[h] . (x, y, z) as g.x * x + g.y * y + g.z * z, with
// the gradient rebuilt from its packed table entry (NoiseBatchTables::gradient): each
// 12-bit field shifted to the top and masked is exactly the double -1, 0 or +1 (z, the
// lowest field, needs no mask: nothing is stored below it).
HWY_INLINE V Grad(VI code, V x, V y, V z) {
  const D d;
  const DI di;
  const VI top = hn::Set(di, static_cast<int64_t>(0xFFF0000000000000ull));
  const V gx = hn::BitCast(d, hn::And(code, top));
  const V gy = hn::BitCast(d, hn::And(hn::ShiftLeft<12>(code), top));
  const V gz = hn::BitCast(d, hn::ShiftLeft<24>(code));
  return hn::Add(hn::Add(hn::Mul(gx, x), hn::Mul(gy, y)), hn::Mul(gz, z));
}

// perlin_noise.cpp's Fade: t * t * t * (t * (t * 6 - 15) + 10).
HWY_INLINE V Fade(V t) {
  const D d;
  const V cubed = hn::Mul(hn::Mul(t, t), t);
  const V inner =
      hn::Add(hn::Mul(t, hn::Sub(hn::Mul(t, hn::Set(d, 6.0)), hn::Set(d, 15.0))), hn::Set(d, 10.0));
  return hn::Mul(cubed, inner);
}

// perlin_noise.cpp's Lerp: a + t * (b - a).
HWY_INLINE V Lerp(V t, V a, V b) {
  return hn::Add(a, hn::Mul(t, hn::Sub(b, a)));
}

// The low and high 32 bits of a perm_pair entry: perm[i] and perm[i + 1].
HWY_INLINE VI Low(VI pair) {
  return hn::And(pair, hn::Set(DI(), 0xFFFFFFFF));
}
HWY_INLINE VI High(VI pair) {
  const hn::RebindToUnsigned<D> du;  // a logical shift: AVX2 has no 64-bit arithmetic one
  return hn::BitCast(DI(), hn::ShiftRight<32>(hn::BitCast(du, pair)));
}

// PerlinNoise::Sample.
HWY_INLINE V Perlin(const NoiseBatchTables& t, V qx, V qy, V qz) {
  const D d;
  const DI di;
  V fx, fy, fz;
  VI cx, cy, cz;
  FloorAndWrap(qx, &fx, &cx);
  FloorAndWrap(qy, &fy, &cy);
  FloorAndWrap(qz, &fz, &cz);
  const V x = hn::Sub(qx, fx);
  const V y = hn::Sub(qy, fy);
  const V z = hn::Sub(qz, fz);
  const V u = Fade(x);
  const V v = Fade(y);
  const V w = Fade(z);

  // p[X], p[X + 1] in one gather, likewise p[A], p[A + 1] and p[B], p[B + 1].
  const VI px = hn::GatherIndex(di, t.perm_pair, cx);
  const VI a = hn::Add(Low(px), cy);
  const VI b = hn::Add(High(px), cy);
  const VI pa = hn::GatherIndex(di, t.perm_pair, a);
  const VI pb = hn::GatherIndex(di, t.perm_pair, b);
  const VI aa = hn::Add(Low(pa), cz);
  const VI ab = hn::Add(High(pa), cz);
  const VI ba = hn::Add(Low(pb), cz);
  const VI bb = hn::Add(High(pb), cz);
  // gradient[i + 1] as a gather from gradient + 1 (i + 1 <= 511: no wrap needed).
  auto g = [&](VI index) { return hn::GatherIndex(di, t.gradient, index); };
  auto g1 = [&](VI index) { return hn::GatherIndex(di, t.gradient + 1, index); };

  const V x1 = hn::Sub(x, hn::Set(d, 1.0));
  const V y1 = hn::Sub(y, hn::Set(d, 1.0));
  const V z1 = hn::Sub(z, hn::Set(d, 1.0));
  const V value = Lerp(w,
                       Lerp(v, Lerp(u, Grad(g(aa), x, y, z), Grad(g(ba), x1, y, z)),
                            Lerp(u, Grad(g(ab), x, y1, z), Grad(g(bb), x1, y1, z))),
                       Lerp(v, Lerp(u, Grad(g1(aa), x, y, z1), Grad(g1(ba), x1, y, z1)),
                            Lerp(u, Grad(g1(ab), x, y1, z1), Grad(g1(bb), x1, y1, z1))));
  return ClampUnit(value);
}

// simplex_noise.cpp's Corner; t > 0 ? t : 0 is its maxsd(t, 0) (and its std::max(0, t)).
HWY_INLINE V SimplexCorner(VI code, V x, V y, V z) {
  const D d;
  V t = hn::Sub(hn::Sub(hn::Sub(hn::Set(d, SimplexNoise::kRadius2), hn::Mul(x, x)), hn::Mul(y, y)),
                hn::Mul(z, z));
  t = hn::IfThenElse(hn::Gt(t, hn::Zero(d)), t, hn::Zero(d));
  t = hn::Mul(t, t);
  return hn::Mul(hn::Mul(t, t), Grad(code, x, y, z));
}

// v + (m ? 1 : 0), the integer offset of a comparison (simplex_noise.cpp's i1, j2, ...):
// a true mask lane is all ones, i.e. -1.
HWY_INLINE VI AddBit(VI v, M m) {
  const DI di;
  return hn::Sub(v, hn::VecFromMask(di, hn::RebindMask(di, m)));
}

// SimplexNoise::Sample.
HWY_INLINE V Simplex(const NoiseBatchTables& tables, V x, V y, V z) {
  const D d;
  const DI di;
  constexpr double kG3 = SimplexNoise::kUnskew;
  const V s = hn::Mul(hn::Add(hn::Add(x, y), z), hn::Set(d, SimplexNoise::kSkew));
  V fi, fj, fk;
  VI ii, jj, kk;
  FloorAndWrap(hn::Add(x, s), &fi, &ii);
  FloorAndWrap(hn::Add(y, s), &fj, &jj);
  FloorAndWrap(hn::Add(z, s), &fk, &kk);
  // static_cast<double>(i + j + k): the double sum of the floors is exact (|each| < 2^51).
  const V t = hn::Mul(hn::Add(hn::Add(fi, fj), fk), hn::Set(d, kG3));
  const V x0 = hn::Sub(x, hn::Sub(fi, t));
  const V y0 = hn::Sub(y, hn::Sub(fj, t));
  const V z0 = hn::Sub(z, hn::Sub(fk, t));

  const M xy = hn::Ge(x0, y0);
  const M xz = hn::Ge(x0, z0);
  const M yz = hn::Ge(y0, z0);
  const M i1 = hn::And(xy, xz);
  const M j1 = hn::AndNot(xy, yz);
  const M k1 = hn::Not(hn::Or(xz, yz));
  const M i2 = hn::Or(xy, xz);
  const M j2 = hn::Or(hn::Not(xy), yz);
  const M k2 = hn::Not(hn::And(xz, yz));

  // x0 - i1 subtracts the int converted to double: 1.0 or +0.0.
  const V one = hn::Set(d, 1.0);
  const V g1 = hn::Set(d, kG3);
  const V g2 = hn::Set(d, 2.0 * kG3);
  const V g3 = hn::Set(d, 3.0 * kG3);
  const V x1 = hn::Add(hn::Sub(x0, hn::IfThenElseZero(i1, one)), g1);
  const V y1 = hn::Add(hn::Sub(y0, hn::IfThenElseZero(j1, one)), g1);
  const V z1 = hn::Add(hn::Sub(z0, hn::IfThenElseZero(k1, one)), g1);
  const V x2 = hn::Add(hn::Sub(x0, hn::IfThenElseZero(i2, one)), g2);
  const V y2 = hn::Add(hn::Sub(y0, hn::IfThenElseZero(j2, one)), g2);
  const V z2 = hn::Add(hn::Sub(z0, hn::IfThenElseZero(k2, one)), g2);
  const V x3 = hn::Add(hn::Sub(x0, one), g3);
  const V y3 = hn::Add(hn::Sub(y0, one), g3);
  const V z3 = hn::Add(hn::Sub(z0, one), g3);

  // p[kk + k] for k in {0, 1} is one perm_pair gather at kk; the middle and the
  // gradient lookups differ per corner.
  const VI pk = hn::GatherIndex(di, tables.perm_pair, kk);
  const VI pk0 = Low(pk);
  const VI pk3 = High(pk);
  const VI pk1 = hn::IfThenElse(hn::RebindMask(di, k1), pk3, pk0);
  const VI pk2 = hn::IfThenElse(hn::RebindMask(di, k2), pk3, pk0);
  const VI vone = hn::Set(di, 1);
  auto perm = [&](VI index) { return hn::GatherIndex(di, tables.perm, index); };
  auto grad = [&](VI index) { return hn::GatherIndex(di, tables.gradient, index); };
  const VI h0 = grad(hn::Add(ii, perm(hn::Add(jj, pk0))));
  const VI h1 = grad(hn::Add(AddBit(ii, i1), perm(hn::Add(AddBit(jj, j1), pk1))));
  const VI h2 = grad(hn::Add(AddBit(ii, i2), perm(hn::Add(AddBit(jj, j2), pk2))));
  const VI h3 = grad(hn::Add(hn::Add(ii, vone), perm(hn::Add(hn::Add(jj, vone), pk3))));

  const V n = hn::Add(hn::Add(hn::Add(SimplexCorner(h0, x0, y0, z0), SimplexCorner(h1, x1, y1, z1)),
                              SimplexCorner(h2, x2, y2, z2)),
                      SimplexCorner(h3, x3, y3, z3));
  return ClampUnit(hn::Mul(hn::Set(d, SimplexNoise::kScale), n));
}

// FractalNoise::Sample: the octave loop of OctaveSum, then the map to [0, 1].
template <NoiseKind kKind>
HWY_INLINE V Fractal(const NoiseBatchTables& t, V px, V py, V pz) {
  const D d;
  V sum = hn::Zero(d);
  for (int i = 0; i < t.octaves; ++i) {
    const V f = hn::Set(d, t.frequency[i]);
    const V qx = hn::Add(hn::Mul(px, f), hn::Set(d, t.offset_x[i]));
    const V qy = hn::Add(hn::Mul(py, f), hn::Set(d, t.offset_y[i]));
    const V qz = hn::Add(hn::Mul(pz, f), hn::Set(d, t.offset_z[i]));
    const V base = kKind == NoiseKind::kSimplex ? Simplex(t, qx, qy, qz) : Perlin(t, qx, qy, qz);
    sum = hn::Add(sum, hn::Mul(hn::Set(d, t.amplitude[i]), base));
  }
  const V mapped =
      hn::Mul(hn::Add(hn::Div(sum, hn::Set(d, t.amplitude_sum)), hn::Set(d, 1.0)), hn::Set(d, 0.5));
  return Clamp(mapped, 0.0, 1.0);
}

template <NoiseKind kKind>
void SampleKind(const NoiseBatchTables& t, const double* x, const double* y, const double* z,
                size_t n, double* out) {
  const D d;
  const size_t lanes = hn::Lanes(d);
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const V v = Fractal<kKind>(t, hn::LoadU(d, x + i), hn::LoadU(d, y + i), hn::LoadU(d, z + i));
    hn::StoreU(v, d, out + i);
  }
  if (i == n) return;
  // The tail through zero-padded copies (0 is a valid point; its lanes are dropped).
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
  HWY_ALIGN double bx[kMaxLanes] = {}, by[kMaxLanes] = {}, bz[kMaxLanes] = {}, bo[kMaxLanes];
  const size_t rest = n - i;
  std::copy(x + i, x + n, bx);
  std::copy(y + i, y + n, by);
  std::copy(z + i, z + n, bz);
  hn::Store(Fractal<kKind>(t, hn::Load(d, bx), hn::Load(d, by), hn::Load(d, bz)), d, bo);
  std::copy(bo, bo + rest, out + i);
}

}  // namespace

void SampleBatch(const NoiseBatchTables& t, const double* x, const double* y, const double* z,
                 size_t n, double* out) {
  if (t.kind == NoiseKind::kSimplex) {
    SampleKind<NoiseKind::kSimplex>(t, x, y, z, n, out);
  } else {
    SampleKind<NoiseKind::kPerlin>(t, x, y, z, n, out);
  }
}

int64_t CurrentTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace cave
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cave {

HWY_EXPORT(SampleBatch);
HWY_EXPORT(CurrentTarget);

namespace {

// CAVE_NOISE_SCALAR=1 (any value but empty or "0") disables every vector target, once,
// before the first dispatch, leaving Highway's portable fallback (HWY_SCALAR with GCC
// before 12.3, which Highway's EMU128 miscompiles on; HWY_EMU128 otherwise). Function-local static:
// thread-safe initialisation.
void ApplyTargetPolicy() {
  static const bool applied = [] {
    const char* value = std::getenv("CAVE_NOISE_SCALAR");
    if (value != nullptr && value[0] != '\0' && std::strcmp(value, "0") != 0) {
      hwy::DisableTargets(HWY_TARGETS & ~(HWY_EMU128 | HWY_SCALAR));
    }
    return true;
  }();
  (void)applied;
}

// hwy::SupportedAndGeneratedTargets(). Highway 1.0.3's SupportedTargets() initialises the
// dispatch choice with every detected target before it applies DisableTargets (the
// dispatch trampoline, its usual caller, narrows the choice again afterwards); called
// directly it would leave Sample() on a disabled target. Resetting the choice makes the
// next dispatch redo it.
std::vector<int64_t> EnumerateTargets() {
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  hwy::GetChosenTarget().DeInit();
  return targets;
}

// Top 12 bits (sign and exponent) of -1.0, 0.0 or +1.0, which fix the value.
uint64_t Top12(double v) {
  assert(v == -1.0 || v == 0.0 || v == 1.0);
  return std::bit_cast<uint64_t>(v) >> 52;
}

}  // namespace

NoiseBatch::NoiseBatch(const FractalNoise& noise) : params_(noise.params()) {
  NoiseBatchTables& t = tables_;
  t.kind = params_.kind;
  t.octaves = params_.octaves;
  t.amplitude_sum = noise.amplitude_sum();
  // The same doubling and halving as OctaveSum (exact: powers of two).
  double frequency = params_.frequency;
  double amplitude = 1.0;
  for (int i = 0; i < FractalNoise::kMaxOctaves; ++i) {
    t.frequency[i] = frequency;
    t.amplitude[i] = amplitude;
    t.offset_x[i] = noise.offset(i).x;
    t.offset_y[i] = noise.offset(i).y;
    t.offset_z[i] = noise.offset(i).z;
    frequency *= 2.0;
    amplitude *= 0.5;
  }
  const LatticeHash& p = noise.hash();
  constexpr int kEntries = 2 * LatticeHash::kSize;
  for (int i = 0; i < kEntries; ++i) {
    t.perm[i] = p[i];
    t.perm_pair[i] = p[i] | static_cast<int64_t>(p[(i + 1) % kEntries]) << 32;
    const int h = params_.kind == NoiseKind::kSimplex ? p[i] % 12 : p[i] & 15;
    const LatticeGradient& g = kEdgeGradients[h];
    t.gradient[i] = static_cast<int64_t>(Top12(g.x) << 52 | Top12(g.y) << 40 | Top12(g.z) << 28);
  }
}

void NoiseBatch::Sample(const double* x, const double* y, const double* z, size_t n,
                        double* out) const {
#ifndef NDEBUG
  // The header's range: |c| * frequency * 2^(octaves - 1) + 256 < 2^50.
  const double limit = (0x1p50 - 256.0) / tables_.frequency[tables_.octaves - 1];
  for (size_t i = 0; i < n; ++i) {
    assert(std::abs(x[i]) < limit && std::abs(y[i]) < limit && std::abs(z[i]) < limit);
  }
#endif
  ApplyTargetPolicy();
  HWY_DYNAMIC_DISPATCH(SampleBatch)(tables_, x, y, z, n, out);
}

std::string NoiseBatchTargetName() {
  ApplyTargetPolicy();
  return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CurrentTarget)());
}

std::vector<std::string> NoiseBatchTargets() {
  ApplyTargetPolicy();
  std::vector<std::string> names;
  for (int64_t target : EnumerateTargets()) names.push_back(hwy::TargetName(target));
  return names;
}

bool ForceNoiseBatchTargetForTest(const std::string& name) {
  ApplyTargetPolicy();
  // Enumerate without the previous mock, which hides every other target.
  hwy::SetSupportedTargetsForTest(0);
  if (name.empty()) return true;
  for (int64_t target : EnumerateTargets()) {
    if (name == hwy::TargetName(target)) {
      hwy::SetSupportedTargetsForTest(target);
      return true;
    }
  }
  return false;
}

}  // namespace cave
#endif  // HWY_ONCE
