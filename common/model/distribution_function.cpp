#include "common/model/distribution_function.h"

#include <cassert>
#include <utility>

#include "common/distribution/bias.h"

namespace cave {

DistributionFunction::DistributionFunction(Foundation foundation, const NoiseParams& noise,
                                           double bias, double noise_scale,
                                           const SpeleothemField* speleothems)
    : foundation_(std::move(foundation)),
      noise_(noise),
      bias_(bias),
      noise_scale_(noise_scale),
      speleothems_(speleothems) {
  assert(bias > 0.0 && bias < 1.0);
  assert(noise_scale > 0.0);
}

bool DistributionFunction::IsStone(const glm::dvec3& p, SampleCounters* counters) const {
  if (counters != nullptr) ++counters->calls;
  const double t = foundation_.NormalisedDistance(p);
  if (t >= 1.0) return true;
  if (counters != nullptr) ++counters->noise;
  if (Bias(t, bias_) > noise_.Sample(p * noise_scale_)) return true;
  return speleothems_ != nullptr && speleothems_->IsStone(p);
}

}  // namespace cave
