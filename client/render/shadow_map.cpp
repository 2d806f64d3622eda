#include "client/render/shadow_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "client/render/rasteriser.h"

namespace cave::render {
namespace {

// Extra height allowance per unit of tap distance, so a tap on a curved wall is not
// shadowed by the wall's own bulge.
constexpr double kShadowConeBias = 0.5;

// Golden-angle spiral over the unit disk, even in area.
const std::array<glm::dvec2, kShadowTaps> kTaps = [] {
  std::array<glm::dvec2, kShadowTaps> taps;
  for (int i = 0; i < kShadowTaps; ++i) {
    const double r = std::sqrt((i + 0.5) / kShadowTaps), phi = kGoldenAngle * i;
    taps[i] = {r * std::cos(phi), r * std::sin(phi)};
  }
  return taps;
}();

}  // namespace

double ShadowMap::Lit(const glm::dvec3& p, const glm::dvec3& normal, double softness,
                      const glm::dvec2& turn) const {
  const double facing = glm::dot(normal, toward_light);
  if (!(facing > 0)) return 0.0;
  const glm::dvec3 q = p + normal * (1.5 * texel);
  const double u = (glm::dot(q, u_axis) - u0) / texel, v = (glm::dot(q, v_axis) - v0) / texel;
  const double h = glm::dot(q, toward_light) + texel;
  // Height change of the surface's plane per texel along u and v.
  const double slope_u = -glm::dot(normal, u_axis) / std::max(facing, 0.2) * texel;
  const double slope_v = -glm::dot(normal, v_axis) / std::max(facing, 0.2) * texel;
  const double scale = softness / texel;
  int lit = 0;
  for (const glm::dvec2& tap : kTaps) {
    const double du = (tap.x * turn.x - tap.y * turn.y) * scale;
    const double dv = (tap.x * turn.y + tap.y * turn.x) * scale;
    const double r = glm::length(tap) * scale;
    const int iu = static_cast<int>(std::floor(u + du)), iv = static_cast<int>(std::floor(v + dv));
    lit += iu < 0 || iv < 0 || iu >= size_u || iv >= size_v ||
           height[static_cast<size_t>(iv) * size_u + iu] <=
               h + du * slope_u + dv * slope_v + kShadowConeBias * r * texel;
  }
  return static_cast<double>(lit) / kShadowTaps;
}

ShadowMap MakeShadowMap(const Mesh& mesh, const glm::dvec3& toward_light,
                        const std::vector<HalfSpace>& planes, const glm::dvec3& lo,
                        const glm::dvec3& hi, int size) {
  ShadowMap map;
  map.toward_light = toward_light;
  const glm::dvec3 helper =
      std::fabs(toward_light.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  map.u_axis = glm::normalize(glm::cross(helper, toward_light));
  map.v_axis = glm::cross(toward_light, map.u_axis);
  double u1 = -std::numeric_limits<double>::infinity(), v1 = u1;
  map.u0 = map.v0 = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c = Corner(lo, hi, corner);
    map.u0 = std::min(map.u0, glm::dot(c, map.u_axis));
    map.v0 = std::min(map.v0, glm::dot(c, map.v_axis));
    u1 = std::max(u1, glm::dot(c, map.u_axis));
    v1 = std::max(v1, glm::dot(c, map.v_axis));
  }
  map.texel = std::max({u1 - map.u0, v1 - map.v0, 1e-9}) / size;
  map.size_u = std::min(size, static_cast<int>(std::ceil((u1 - map.u0) / map.texel)) + 1);
  map.size_v = std::min(size, static_cast<int>(std::ceil((v1 - map.v0) / map.texel)) + 1);
  map.height.assign(static_cast<size_t>(map.size_u) * map.size_v,
                    -std::numeric_limits<float>::infinity());
  // Texel coordinates (u, v) and height toward the light.
  const auto to_light = [&map](const glm::dvec3& p) {
    return glm::dvec3((glm::dot(p, map.u_axis) - map.u0) / map.texel,
                      (glm::dot(p, map.v_axis) - map.v0) / map.texel,
                      glm::dot(p, map.toward_light));
  };
  ForEachClipped(mesh, glm::dvec3(0.0), to_light, planes, [&](const Polygon& poly, int n, bool) {
    for (int i = 1; i + 1 < n; ++i) {
      const glm::dvec3 c[3] = {poly[0].p, poly[i].p, poly[i + 1].p};
      const glm::dvec2 s[3] = {{c[0].x, c[0].y}, {c[1].x, c[1].y}, {c[2].x, c[2].y}};
      const double area = EdgeFunction(s[0], s[1], s[2]);
      if (!(std::fabs(area) > 1e-12)) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({c[0].x, c[1].x, c[2].x}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({c[0].y, c[1].y, c[2].y}))));
      const int x1 = std::min(map.size_u - 1, static_cast<int>(std::max({c[0].x, c[1].x, c[2].x})));
      const int y1 = std::min(map.size_v - 1, static_cast<int>(std::max({c[0].y, c[1].y, c[2].y})));
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const glm::dvec2 p(x + 0.5, y + 0.5);
          const double w0 = EdgeFunction(s[1], s[2], p) / area;
          const double w1 = EdgeFunction(s[2], s[0], p) / area;
          const double w2 = 1 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          float& h = map.height[static_cast<size_t>(y) * map.size_u + x];
          h = std::max(h, static_cast<float>(w0 * c[0].z + w1 * c[1].z + w2 * c[2].z));
        }
      }
    }
  });
  return map;
}

}  // namespace cave::render
