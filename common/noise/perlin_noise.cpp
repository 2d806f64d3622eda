#include "common/noise/perlin_noise.h"

#include <algorithm>

namespace cave {
namespace {

// Perlin's grad(hash, x, y, z) as a table: kEdgeGradients[h & 15] is the gradient his
// code's bit tests select (entries 12..15 repeat four of the twelve directions so that
// & 15 needs no modulo). Multiplying by +-1 or 0 and adding is exact, so
// g.x*x + g.y*y + g.z*z equals his (+-u) + (+-v) (up to the sign of a zero result).
double Grad(int hash, double x, double y, double z) {
  const LatticeGradient& g = kEdgeGradients[hash & 15];
  return g.x * x + g.y * y + g.z * z;
}

// 6t^5 - 15t^4 + 10t^3: C2-continuous across cell faces (Perlin 2002).
double Fade(double t) {
  return t * t * t * (t * (t * 6 - 15) + 10);
}

double Lerp(double t, double a, double b) {
  return a + t * (b - a);
}

}  // namespace

// Bounds behind kLipschitz and the clamp. Inside a cell with local coordinates
// p in [0,1]^3, n(p) = sum over the 8 corners c of w_c(p) * g_c.(p - c), where w_c is a
// product of fades (weights >= 0) and g_c one of the 12 gradients. n is linear in each
// g_c, so for a fixed p and unit direction e the worst case over all hash tables is
// sum_c max_g [ (e.grad w_c)(g.(p - c)) + w_c (e.g) ]; likewise for the value. These
// were maximised numerically over p and e (grid, then pattern search from 20000 random
// starts):
//   max n = 1.036353811 (near p = (0.5185, 0.5, 0.3553)), hence the clamp;
//   max |grad n| = 3.75, attained at the cell centre along an axis: there
//     fade'(1/2) = 15/8, |d w_c/dx| = 15/32, and each corner can reach g.(p - c) = 1 with
//     g_x = 0, giving 8 * 15/32 = 3.75 exactly.
double PerlinNoise::Sample(double x, double y, double z) const {
  const int64_t fx = FloorToInt64(x);
  const int64_t fy = FloorToInt64(y);
  const int64_t fz = FloorToInt64(z);
  // & 255 on two's complement wraps negative cells correctly.
  const int X = static_cast<int>(fx & 255);
  const int Y = static_cast<int>(fy & 255);
  const int Z = static_cast<int>(fz & 255);
  // Exact: the fractional part of a double is representable.
  x -= static_cast<double>(fx);
  y -= static_cast<double>(fy);
  z -= static_cast<double>(fz);
  const double u = Fade(x);
  const double v = Fade(y);
  const double w = Fade(z);

  const LatticeHash& p = hash_;
  const int A = p[X] + Y;
  const int AA = p[A] + Z;
  const int AB = p[A + 1] + Z;
  const int B = p[X + 1] + Y;
  const int BA = p[B] + Z;
  const int BB = p[B + 1] + Z;

  const double value =
      Lerp(w,
           Lerp(v, Lerp(u, Grad(p[AA], x, y, z), Grad(p[BA], x - 1, y, z)),
                Lerp(u, Grad(p[AB], x, y - 1, z), Grad(p[BB], x - 1, y - 1, z))),
           Lerp(v, Lerp(u, Grad(p[AA + 1], x, y, z - 1), Grad(p[BA + 1], x - 1, y, z - 1)),
                Lerp(u, Grad(p[AB + 1], x, y - 1, z - 1), Grad(p[BB + 1], x - 1, y - 1, z - 1))));
  return std::clamp(value, -1.0, 1.0);
}

}  // namespace cave
