// The cut of the cut-away view (RenderOptions::cutaway) and the block of rock around
// the cave that it leaves: the plane through the centre of the mesh's bounds,
// perpendicular to the axis nearest the view direction, and the half of the grown
// bounding box beyond it, drawn into the sample buffers after the mesh.
//
// Internal to client/render. Thread safety: pure functions and plain values.
#pragma once

#include <glm/vec3.hpp>

#include "client/render/rasteriser.h"
#include "client/render/scene.h"

namespace cave::render {

// The cut of RenderOptions::cutaway: the plane dot(normal, p) = offset, normal a unit
// axis toward the eye, and the half of the rock block that stays.
struct Cut {
  int axis = 2;
  glm::dvec3 normal{0.0, 0.0, 1.0};
  double offset = 0;
  glm::dvec3 block_lo{0.0}, block_hi{0.0};
};

// The cut for the bounding box lo..hi seen from the direction `toward_eye`; the block is
// the box grown by kBlockMargin of its largest side, less the eye's half.
Cut MakeCut(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& toward_eye);

// Puts the rock block of the cut-away view in front of every sample where the ray
// enters it through stone: through one of its outer faces, or through the cut where
// the first wall behind it shows its back (the mesh being closed, the cut point is
// then in the rock) or nothing. Precondition: the eye is outside the block.
void AddBlock(const Cut& cut, const View& view, SampleBuffers* buffers);

}  // namespace cave::render
