// The shadow map of the cut-away view's key light: an orthographic depth map of the
// clipped mesh seen from the light, and soft shadow lookups in it (a disk of taps with
// receiver-plane bias, turned per pixel by the ambient-occlusion pass's dither).
//
// Memory: 4 bytes per texel, at most kMaxShadowSize^2 texels (16 MB).
// Internal to client/render. Thread safety: a built map is immutable.
#pragma once

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "client/render/scene.h"
#include "common/mesh/mesh.h"

namespace cave::render {

// Texels along the longer side of the shadow map: about one per sample along the
// image's longer side, at most kMaxShadowSize (16 MB).
constexpr int kMaxShadowSize = 2048;
constexpr int kShadowTaps = 12;
constexpr double kShadowSoftness = 0.012;  // penumbra radius, of the largest side

// Depth map of the mesh seen from a directional light, for shadows.
struct ShadowMap {
  glm::dvec3 toward_light, u_axis, v_axis;
  double u0 = 0, v0 = 0, texel = 1;
  int size_u = 0, size_v = 0;
  std::vector<float> height;  // highest dot(p, toward_light) per texel; -infinity if none

  // Share of the key light reaching p (surface normal `normal`) in [0, 1]: kShadowTaps
  // depth comparisons over a disk of radius `softness` across the light (a soft
  // penumbra, like light from a patch of sky), its taps turned by the unit vector
  // `turn` (cos, sin). Each tap is compared against the plane of the surface at p
  // rather than p's own height (receiver plane bias), and the point is lifted off its
  // surface by a texel and a half.
  double Lit(const glm::dvec3& p, const glm::dvec3& normal, double softness,
             const glm::dvec2& turn) const;
};

// Orthographic depth rasterisation of the mesh (clipped by `planes`) seen from
// `toward_light`, covering the box lo..hi with `size` texels along the longer side.
ShadowMap MakeShadowMap(const Mesh& mesh, const glm::dvec3& toward_light,
                        const std::vector<HalfSpace>& planes, const glm::dvec3& lo,
                        const glm::dvec3& hi, int size);

}  // namespace cave::render
