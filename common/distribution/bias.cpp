#include "common/distribution/bias.h"

#include <cassert>
#include <cmath>

namespace cave {

double Bias(double t, double b) {
  return BiasWith(t, BiasExponent(b));
}

double BiasExponent(double b) {
  assert(b > 0.0 && b < 1.0);
  return std::log(b) / std::log(0.5);
}

double BiasWith(double t, double exponent) {
  assert(t >= 0.0 && t <= 1.0);
  return std::pow(t, exponent);
}

double Gain(double t, double g) {
  assert(t >= 0.0 && t <= 1.0);
  assert(g > 0.0 && g < 1.0);
  if (t < 0.5) return Bias(2.0 * t, 1.0 - g) / 2.0;
  return 1.0 - Bias(2.0 - 2.0 * t, 1.0 - g) / 2.0;
}

}  // namespace cave
