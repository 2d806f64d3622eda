#include "common/speleothem/stalactite_profile.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cave {

double StalactiteLength(double r, double scale) {
  assert(r > 0.0 && scale > 0.0);
  return scale * (0.75 * std::pow(r, 4.0 / 3.0) - std::pow(r, 2.0 / 3.0) - std::log(r) / 3.0);
}

double StalactiteHeight(double radius, double scale) {
  return StalactiteProfile(radius, scale, 0.0);
}

double StalactiteProfile(double radius, double scale, double d) {
  assert(radius > 1.0 && scale > 0.0 && d >= 0.0);
  if (d > radius) return 0.0;
  return StalactiteLength(radius, scale) - StalactiteLength(std::max(d, 1.0), scale);
}

}  // namespace cave
