#include "common/noise/simplex_noise.h"

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace cave {
namespace {

constexpr double kF3 = SimplexNoise::kSkew;
constexpr double kG3 = SimplexNoise::kUnskew;
constexpr double kRadius2 = SimplexNoise::kRadius2;

// max(0, t) without a branch. For max(0, t) followed by the products below GCC emits
// a data-dependent jump, which mispredicts often on scattered points; maxsd is exact
// and gives the same result (+0 for t <= 0).
double ClampToNonNegative(double t) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(t), _mm_setzero_pd()));
#else
  return std::max(0.0, t);
#endif
}

// One corner's contribution, computed unconditionally instead of Gustavson's early-out
// (t clamped at 0) to keep the sample free of unpredictable branches. Forced inline:
// GCC otherwise calls it four times.
[[gnu::always_inline]] inline double Corner(int hash, double x, double y, double z) {
  const LatticeGradient& g = kEdgeGradients[hash % 12];  // Gustavson's grad3
  double t = ClampToNonNegative(kRadius2 - x * x - y * y - z * z);
  t *= t;
  return t * t * (g.x * x + g.y * y + g.z * z);
}

}  // namespace

double SimplexNoise::Sample(double x, double y, double z) const {
  // Skew the input to find the cell (i, j, k) of the cubic lattice it falls in.
  const double s = (x + y + z) * kF3;
  const int64_t i = FloorToInt64(x + s);
  const int64_t j = FloorToInt64(y + s);
  const int64_t k = FloorToInt64(z + s);
  // Unskew the cell origin back to (x, y, z) space; offsets from it.
  const double t = static_cast<double>(i + j + k) * kG3;
  const double x0 = x - (static_cast<double>(i) - t);
  const double y0 = y - (static_cast<double>(j) - t);
  const double z0 = z - (static_cast<double>(k) - t);

  // Which of the six tetrahedra: the second corner steps along the largest offset,
  // the third along the two largest. Same choice as Gustavson's if-tree, ties
  // included, written with comparisons instead of branches.
  const bool xy = x0 >= y0;
  const bool xz = x0 >= z0;
  const bool yz = y0 >= z0;
  const int i1 = xy && xz;
  const int j1 = !xy && yz;
  const int k1 = !xz && !yz;
  const int i2 = xy || xz;
  const int j2 = !xy || yz;
  const int k2 = !xz || !yz;

  const double x1 = x0 - i1 + kG3;
  const double y1 = y0 - j1 + kG3;
  const double z1 = z0 - k1 + kG3;
  const double x2 = x0 - i2 + 2.0 * kG3;
  const double y2 = y0 - j2 + 2.0 * kG3;
  const double z2 = z0 - k2 + 2.0 * kG3;
  const double x3 = x0 - 1.0 + 3.0 * kG3;
  const double y3 = y0 - 1.0 + 3.0 * kG3;
  const double z3 = z0 - 1.0 + 3.0 * kG3;

  const LatticeHash& p = hash_;
  const int ii = static_cast<int>(i & 255);
  const int jj = static_cast<int>(j & 255);
  const int kk = static_cast<int>(k & 255);
  const double n = Corner(p[ii + p[jj + p[kk]]], x0, y0, z0) +
                   Corner(p[ii + i1 + p[jj + j1 + p[kk + k1]]], x1, y1, z1) +
                   Corner(p[ii + i2 + p[jj + j2 + p[kk + k2]]], x2, y2, z2) +
                   Corner(p[ii + 1 + p[jj + 1 + p[kk + 1]]], x3, y3, z3);
  return std::clamp(kScale * n, -1.0, 1.0);
}

}  // namespace cave
