// The comparison kernel, compiled once per Highway target (foreach_target.h includes
// this file again for every target; the HWY_ONCE part builds the dispatch table).

// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/distribution/bias_batch.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
// clang-format on

#include <cassert>
#include <cmath>

#include "common/distribution/bias.h"
#include "common/distribution/bias_batch.h"

HWY_BEFORE_NAMESPACE();
namespace cave {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

// The margin and the floors of bias_batch.h.
constexpr double kRelativeMargin = 1e-9;
constexpr double kTinyT = 1e-300;
constexpr double kTinyPower = 1e-280;

}  // namespace

void BiasAboveKernel(const double* t, const double* noise, size_t n, double exponent,
                     uint8_t* above) {
  using D = hn::ScalableTag<double>;
  const D d;
  const size_t lanes = hn::Lanes(d);
  const auto e = hn::Set(d, exponent);
  const auto margin = hn::Set(d, kRelativeMargin);
  const auto tiny_t = hn::Set(d, kTinyT);
  const auto tiny_power = hn::Set(d, kTinyPower);
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto vt = hn::LoadU(d, t + i);
    const auto vn = hn::LoadU(d, noise + i);
    // Log of a lane below kTinyT (0 included) is never used: such lanes are uncertain.
    const auto safe_t = hn::Max(vt, tiny_t);
    const auto power = hn::Exp(d, hn::Mul(e, hn::Log(d, safe_t)));
    const auto tolerance = hn::Mul(hn::Max(power, hn::Abs(vn)), margin);
    const auto diff = hn::Sub(power, vn);
    const auto sure_above = hn::Gt(diff, tolerance);
    const auto sure_below = hn::Lt(diff, hn::Neg(tolerance));
    const auto usable = hn::And(hn::Gt(vt, tiny_t), hn::Gt(power, tiny_power));
    const auto certain = hn::And(usable, hn::Or(sure_above, sure_below));
    uint8_t above_bits[8] = {}, certain_bits[8] = {};
    hn::StoreMaskBits(d, sure_above, above_bits);
    hn::StoreMaskBits(d, certain, certain_bits);
    for (size_t k = 0; k < lanes; ++k) {
      const bool sure = (certain_bits[k / 8] >> (k % 8)) & 1;
      above[i + k] =
          sure ? (above_bits[k / 8] >> (k % 8)) & 1 : BiasWith(t[i + k], exponent) > noise[i + k];
    }
  }
  for (; i < n; ++i) above[i] = BiasWith(t[i], exponent) > noise[i];  // the tail: few lanes
}

}  // namespace HWY_NAMESPACE
}  // namespace cave
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cave {

HWY_EXPORT(BiasAboveKernel);

void BiasAboveBatch(const double* t, const double* noise, size_t n, double exponent,
                    uint8_t* above) {
#ifndef NDEBUG
  assert(exponent > 0.0 && std::isfinite(exponent));
  for (size_t i = 0; i < n; ++i) assert(t[i] >= 0.0 && t[i] <= 1.0 && std::isfinite(noise[i]));
#endif
  HWY_DYNAMIC_DISPATCH(BiasAboveKernel)(t, noise, n, exponent, above);
}

}  // namespace cave
#endif  // HWY_ONCE
