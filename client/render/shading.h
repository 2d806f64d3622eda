// The lighting of the mesh renderer: the two looks (cut-away and inside), the
// per-render light set-up, the colour of one visible sample (albedo tinted by height
// and grain; torch, key light and ambient; wireframe ink; darkening with depth), the
// background gradient, and the final highlight roll-off and gamma encoding.
//
// Internal to client/render. Thread safety: pure functions (Encode's table is built
// once, thread-safely, on first use).
#pragma once

#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "client/render/cutaway_block.h"

namespace cave::render {

// The torch is held a little up and to the right of the eye (in units of the mean
// visible distance), so its light does not fall quite flat on the bumps.
const glm::dvec2 kTorchOffset{0.1, 0.08};

// Light strengths of the two views.
struct Look {
  double sun;          // key light
  double torch;        // light near the eye, at torch_reach
  double torch_reach;  // falloff distance of the torch, of the mean visible distance (so
                       // the exposure does not depend on the cave's size)
  double gloss;        // strength of the torch's highlight on the walls (a wet sheen)
  double ambient;
  double fog_max;   // darkening at the far end of the depth range
  double exposure;  // scale before the highlight roll-off
};
// Outside: the sun in through the cut, a fill from the eye, darkening into the hole.
// Inside: mostly the torch, whose falloff with a mild darkening shows the distance.
constexpr Look kCutawayLook{1.0, 0.2, 1.0, 0.0, 1.5, 0.6, 1.0};
constexpr Look kInsideLook{0.08, 5.0, 0.2, 0.35, 0.06, 0.5, 1.5};
// Key light direction of the inside view (from above); the cut-away derives its own.
const glm::dvec3 kInsideSun = glm::normalize(glm::dvec3(0.3, 1.0, 0.2));

// Per-render constants of the lighting.
struct Lighting {
  Look look;
  glm::dvec3 eye, torch, sun;    // sun: unit, toward the key light
  double y_low = 0, y_span = 1;  // height tint range
  double torch_reach = 1;        // distance at which the torch has strength look.torch
  // Darkening toward kFogColour grows linearly over [fog_near, fog_near + fog_span] up
  // to fog_max. Inside: of the distance from the eye, over the visible range; fog_max
  // is smaller when that range is shallow against its distance (a wall seen face on
  // should not get a dark vignette). Cut-away (cut non-null): of the depth of a wall
  // behind the cut, so the cave darkens into the hole; the block keeps flat faces.
  const Cut* cut = nullptr;
  double fog_near = 0, fog_span = 1, fog_max = 0;
};

// Colour of a visible sample (linear, before the roll-off); `open` and `lit` from
// PixelTerms, `grain` the albedo factor, `line` the wireframe coverage.
glm::dvec3 Shade(const Lighting& l, const glm::dvec3& world, const glm::dvec3& normal, bool stone,
                 double open, double lit, double grain, double line);

// The background at `y_fraction` (0 top, 1 bottom) of the picture.
glm::dvec3 Background(double y_fraction);

// Soft highlight roll-off, then gamma: one channel of linear colour to 8 bits.
uint8_t Encode(double linear, double exposure);

}  // namespace cave::render
