#include "client/render/shading.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cave::render {
namespace {

// Look constants, chosen by eye on lattice caves of depth 6 to 8 (linear RGB, before
// the highlight roll-off and gamma encoding at the end).
const glm::dvec3 kWallLow{0.46, 0.36, 0.26};   // limestone albedo at the bottom
const glm::dvec3 kWallHigh{0.62, 0.55, 0.46};  // ... and at the top
const glm::dvec3 kRock{0.10, 0.105, 0.12};     // the stone side: block, section, back faces
const glm::dvec3 kSunColour{1.00, 0.87, 0.70};
const glm::dvec3 kTorchColour{1.00, 0.80, 0.56};  // warm, like a flame
const glm::dvec3 kSkyAmbient{0.17, 0.18, 0.21};
const glm::dvec3 kGroundAmbient{0.06, 0.055, 0.05};
const glm::dvec3 kFogColour{0.010, 0.011, 0.014};  // distance darkens toward this
const glm::dvec3 kLineColour{0.015, 0.012, 0.010};
constexpr double kLineOpacity = 0.85;
const glm::dvec3 kBackgroundTop{0.10, 0.11, 0.14};
const glm::dvec3 kBackgroundBottom{0.015, 0.015, 0.02};
constexpr int kGlossSquarings = 5;  // highlight exponent 2^5 = 32

}  // namespace

glm::dvec3 Shade(const Lighting& l, const glm::dvec3& world, const glm::dvec3& normal, bool stone,
                 double open, double lit, double grain, double line) {
  const double distance = glm::length(l.eye - world);
  const glm::dvec3 to_torch = l.torch - world;
  const double torch_distance = glm::length(to_torch);
  const glm::dvec3 torch_dir = torch_distance > 0 ? to_torch / torch_distance : glm::dvec3(0.0);
  const glm::dvec3 albedo =
      grain *
      (stone ? kRock : kWallLow + (kWallHigh - kWallLow) * Clamp01((world.y - l.y_low) / l.y_span));
  const double sun = l.look.sun * std::max(0.0, glm::dot(normal, l.sun)) * lit;
  // 2 / (1 + r^2): inverse-square far away, softened near the torch, 1 at torch_reach.
  const double r = torch_distance / l.torch_reach;
  const double torch =
      l.look.torch * 2.0 / (1.0 + r * r) * std::max(0.0, glm::dot(normal, torch_dir));
  const glm::dvec3 ambient =
      (kGroundAmbient + (kSkyAmbient - kGroundAmbient) * (0.5 + 0.5 * normal.y)) * l.look.ambient;
  glm::dvec3 colour = albedo * (ambient * open + kSunColour * sun + kTorchColour * (torch * open));
  if (l.look.gloss > 0 && !stone && torch > 0) {
    // Blinn-Phong highlight of the torch seen from the eye.
    const glm::dvec3 half = glm::normalize(torch_dir + glm::normalize(l.eye - world));
    double highlight = std::max(0.0, glm::dot(normal, half));
    for (int i = 0; i < kGlossSquarings; ++i) highlight *= highlight;
    colour += kTorchColour * (l.look.gloss * highlight * torch * open);
  }
  colour += (kLineColour - colour) * (kLineOpacity * line);
  if (l.cut && stone) return colour;
  const double depth = l.cut ? l.cut->offset - glm::dot(l.cut->normal, world) : distance;
  const double t = Clamp01((depth - l.fog_near) / l.fog_span);
  return colour + (kFogColour - colour) * (l.fog_max * t);
}

glm::dvec3 Background(double y_fraction) {
  return kBackgroundTop + (kBackgroundBottom - kBackgroundTop) * y_fraction;
}

// Soft highlight roll-off, then gamma (through a table of 2^16 steps: the pow call per
// channel was a tenth of the render time).
uint8_t Encode(double linear, double exposure) {
  static const std::vector<uint8_t> kGamma = [] {
    std::vector<uint8_t> table(65536);
    for (size_t i = 0; i < table.size(); ++i) {
      table[i] = static_cast<uint8_t>(std::pow(i / 65535.0, 1.0 / 2.2) * 255.0 + 0.5);
    }
    return table;
  }();
  const double rolled = 1.0 - std::exp(-exposure * std::max(0.0, linear));
  return kGamma[static_cast<size_t>(rolled * 65535.0 + 0.5)];
}

}  // namespace cave::render
