#include "client/render/ambient_occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace cave::render {
namespace {

// How much the grain varies the albedo (+-), and the rock layers' thickness relative
// to the grain (kGrainSize).
constexpr double kGrainContrast = 0.18;
constexpr double kStrataThickness = 6.0;
// The ambient-occlusion hemisphere: shortest sample (of the radius) and sample count.
constexpr double kAoInner = 0.05;
constexpr int kAoSamples = 10;
constexpr double kAoMaxSpan = 0.08;  // largest hemisphere radius on screen, of the height

// Albedo factor in [1 - kGrainContrast, 1 + kGrainContrast]: mottled limestone on the
// walls (two octaves), gently waving bedding layers in the rock (noise stretched 4:1
// across y, layers about kGrainSize * kStrataThickness thick).
double Grain(const TermParams& t, const glm::dvec3& world, bool stone) {
  const glm::dvec3 q = world * t.grain_frequency + 0.5;  // off the lattice, where noise is 0
  const double n = stone ? t.noise->Sample(q.x / (4 * kStrataThickness), q.y / kStrataThickness,
                                           q.z / (4 * kStrataThickness))
                         : 0.6 * t.noise->Sample(q.x, q.y, q.z) +
                               0.4 * t.noise->Sample(3.1 * q.x, 3.1 * q.y, 3.1 * q.z);
  return 1.0 + kGrainContrast * n;
}

// The 4 x 4 ordered-dither tile: which of the 16 turns each pixel of the tile uses.
constexpr int kDither[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};

using Kernel = std::array<glm::dvec3, kAoSamples>;

// Golden-angle spiral over the hemisphere down to 10 degrees above the surface, with
// lengths spaced geometrically over [kAoInner, 1] so that both the crevices and the
// hollow of the whole cave darken (3 is coprime to 10: every length occurs once).
Kernel AoKernel() {
  static_assert(kAoSamples == 10);
  Kernel kernel;
  for (int i = 0; i < kAoSamples; ++i) {
    const double z = 1.0 - 0.83 * (i + 0.5) / kAoSamples;
    const double r = std::sqrt(1.0 - z * z), phi = kGoldenAngle * i;
    const double length = std::pow(kAoInner, ((i * 3) % kAoSamples) / (kAoSamples - 1.0));
    kernel[i] = glm::dvec3(r * std::cos(phi), r * std::sin(phi), z) * length;
  }
  return kernel;
}

// (cos, sin) of the 16 angles of the dither tile.
std::array<glm::dvec2, 16> DitherTurns() {
  std::array<glm::dvec2, 16> turns;
  for (int i = 0; i < 16; ++i) {
    turns[i] = {std::cos(i * std::numbers::pi / 8.0), std::sin(i * std::numbers::pi / 8.0)};
  }
  return turns;
}

// The pixel-sized depth buffer: the depth of the sample nearest each pixel's centre.
std::vector<float> CentreDepths(const SampleBuffers& b, int ss, int width, int height) {
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<float> depth(pixels);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      depth[static_cast<size_t>(y) * width + x] =
          b.depth[b.Index(x * ss + ss / 2, y * ss + ss / 2)];
    }
  }
  return depth;
}

// Screen-space ambient occlusion against the pixel-sized depth buffer.
struct Occlusion {
  const SampleBuffers& b;
  const View& view;
  const std::vector<float>& depth;  // CentreDepths
  int ss, width;
  double ao_radius;
  Kernel kernel = AoKernel();

  // Ambient visibility in [0, 1] of the surface point at depth d along the sample ray
  // `ray` (View::Ray), with unit world normal `world_normal`, the kernel turned by
  // `turn` (cos, sin).
  double Open(const glm::dvec3& ray, double d, const glm::dvec3& world_normal,
              const glm::dvec2& turn) const {
    const glm::dvec3 p = view.ToViewDirection(ray) * d;
    const glm::dvec3 n = view.ToViewDirection(world_normal);
    const glm::dvec3 helper = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 t0 = glm::normalize(glm::cross(n, helper)), b0 = glm::cross(n, t0);
    const glm::dvec3 t = t0 * turn.x + b0 * turn.y, bt = glm::cross(n, t);
    // Near the eye the hemisphere is shrunk to kAoMaxSpan of the image height on screen,
    // which keeps the depth lookups close together in memory.
    const double radius = std::min(ao_radius, kAoMaxSpan * b.height * d / view.focal);
    double hidden = 0;
    for (const glm::dvec3& k : kernel) {
      const glm::dvec3 q = p + (t * k.x + bt * k.y + n * k.z) * radius;
      if (!(q.z > 0)) continue;
      const double qx = view.centre_x + q.x / q.z * view.focal;
      const double qy = view.centre_y - q.y / q.z * view.focal;
      if (!(qx >= 0 && qy >= 0 && qx < b.width && qy < b.height)) continue;
      // The pixel-sized depth buffer: a quarter of the memory traffic at 2 x 2.
      const double scene = depth[static_cast<size_t>(static_cast<int>(qy) / ss) * width +
                                 static_cast<size_t>(static_cast<int>(qx) / ss)];
      // Far occluders count less; branch-free, as the test is unpredictable.
      const double weight = std::min(1.0, radius / (std::fabs(d - scene) + 1e-12));
      hidden += scene < q.z - 0.05 * radius ? weight : 0.0;
    }
    return 1.0 - hidden / kAoSamples;
  }
};

// The 4 x 4 blur (offsets -2..1) of `open` and `lit`, over the neighbours within 2% of
// the pixel's depth.
PixelTerms Blur(const PixelTerms& raw, const std::vector<float>& depth, int width, int height) {
  PixelTerms out = raw;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t pixel = static_cast<size_t>(y) * width + x;
      if (std::isinf(depth[pixel])) continue;
      float open = 0, lit = 0, count = 0;
      for (int dy = -2; dy <= 1; ++dy) {
        for (int dx = -2; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
          const size_t other = static_cast<size_t>(yy) * width + xx;
          if (!(std::fabs(depth[other] - depth[pixel]) <= 0.02f * depth[pixel])) continue;
          open += raw.open[other];
          lit += raw.lit[other];
          count += 1;
        }
      }
      out.open[pixel] = open / count;
      out.lit[pixel] = lit / count;
    }
  }
  return out;
}

}  // namespace

PixelTerms ComputePixelTerms(const SampleBuffers& b, const View& view, int ss, int width,
                             int height, const TermParams& params) {
  const std::array<glm::dvec2, 16> turns = DitherTurns();
  const std::vector<float> depth = CentreDepths(b, ss, width, height);
  const Occlusion occlusion{b, view, depth, ss, width, params.ao_radius};
  const size_t pixels = depth.size();
  PixelTerms raw{std::vector<float>(pixels, 1.0f), std::vector<float>(pixels, 1.0f),
                 std::vector<float>(pixels, 1.0f), std::vector<uint8_t>(pixels, 0)};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int sx = x * ss + ss / 2, sy = y * ss + ss / 2;
      const size_t index = b.Index(sx, sy), pixel = static_cast<size_t>(y) * width + x;
      const double d = depth[pixel];
      if (std::isinf(d)) continue;
      const glm::dvec2& turn = turns[kDither[(y & 3) * 4 + (x & 3)]];
      const glm::dvec3 world_normal(b.normal[index]);
      const glm::dvec3 ray = view.Ray(sx + 0.5, sy + 0.5);
      const glm::dvec3 world = view.eye + ray * d;
      raw.stone[pixel] = b.stone[index];
      raw.grain[pixel] = static_cast<float>(Grain(params, world, b.stone[index] != 0));
      if (params.shadows) {
        raw.lit[pixel] =
            static_cast<float>(params.shadows->Lit(world, world_normal, params.softness, turn));
      }
      raw.open[pixel] = static_cast<float>(occlusion.Open(ray, d, world_normal, turn));
    }
  }
  return Blur(raw, depth, width, height);
}

}  // namespace cave::render
