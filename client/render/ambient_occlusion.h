// The per-pixel pass of the mesh renderer, after rasterisation: screen-space ambient
// occlusion from the depth buffer, and at the same sample the shadow map's share of
// the key light and the surface grain, all blurred over a 4 x 4 dither tile. The
// results (PixelTerms) feed the shading of every sample of the pixel.
//
// Internal to client/render. Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "client/render/rasteriser.h"
#include "client/render/scene.h"
#include "client/render/shadow_map.h"
#include "common/noise/perlin_noise.h"

namespace cave::render {

// Surface grain: feature size as a fraction of the largest side (a couple of lattice
// units).
constexpr double kGrainSize = 0.012;
// Ambient occlusion: hemisphere radius as a fraction of the largest side of the
// bounding box (about a quarter of the cave's radius).
constexpr double kAoRadius = 0.12;

// Per-pixel shading terms, computed once for the sample nearest the pixel's centre: the
// ambient visibility `open`, the share of the key light `lit` (1 without shadows), and
// the albedo factor `grain` of that sample's material `stone`.
struct PixelTerms {
  std::vector<float> open, lit, grain;
  std::vector<uint8_t> stone;
};

// The inputs of ComputePixelTerms besides the buffers (pointers not owned).
struct TermParams {
  double ao_radius = 1;
  const ShadowMap* shadows = nullptr;  // null: no shadows
  double softness = 0;                 // penumbra radius
  const PerlinNoise* noise = nullptr;
  double grain_frequency = 1;  // per unit length: 1 / (kGrainSize * scale)
};

// Ambient visibility is screen-space ambient occlusion (after Mittring 2007, with the
// range check of later variants): the share of kAoSamples points in the hemisphere of
// `ao_radius` above the surface that the depth buffer does not hide. Both terms turn
// their sample patterns by one of 16 angles in a 4 x 4 ordered-dither tile, and a 4 x 4
// blur that skips pixels at a different depth averages the tile out: deterministic, no
// noise, no halos across silhouettes.
PixelTerms ComputePixelTerms(const SampleBuffers& b, const View& view, int ss, int width,
                             int height, const TermParams& params);

}  // namespace cave::render
