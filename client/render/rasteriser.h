// The rasteriser of the mesh renderer: clipping of triangles against half-spaces
// (Sutherland-Hodgman), supersampled z-buffer rasterisation of both faces into the
// sample buffers with perspective-correct normals and the wireframe's line coverage,
// and the ink outlines drawn from the finished buffers. The shadow map reuses the
// clipping (ForEachClipped) with its own projection.
//
// Internal to client/render. Thread safety: pure functions; buffers are the caller's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "client/render/mesh_renderer.h"
#include "client/render/scene.h"
#include "common/mesh/mesh.h"

namespace cave::render {

// A polygon corner during clipping.
struct ClipVertex {
  glm::dvec3 p, normal;
  bool edge_to_next = true;  // the edge to the next corner lies on a mesh edge
};

// A triangle clipped by two half-spaces has at most 5 corners.
constexpr int kMaxCorners = 5;
using Polygon = std::array<ClipVertex, kMaxCorners>;

// What the rasteriser leaves per sample; lighting runs afterwards on the visible
// samples only, once the visible distance range is known.
struct SampleBuffers {
  int width = 0, height = 0;
  std::vector<float> depth;       // view depth; +infinity where nothing was drawn
  std::vector<glm::vec3> normal;  // unit, world space, toward the eye's side for stone
  std::vector<uint8_t> line;      // wireframe coverage, 0..255
  std::vector<uint8_t> stone;     // 1 where the stone side won (a back face or the block)
  size_t Index(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
  }
};

// Empty buffers of width x height samples: depth +infinity, everything else zero.
SampleBuffers MakeSampleBuffers(int width, int height);

// Twice the signed area of the screen triangle (a, b, p), (b - a) x (p - a): zero on
// the line through a and b, its sign telling the side.
inline double EdgeFunction(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// Sutherland-Hodgman: clips the convex polygon poly[0, n) to `h` in place; returns the
// new corner count.
int Clip(const HalfSpace& h, int n, Polygon* poly);

// Calls draw(corners, n, back_face) for every drawable triangle of the mesh clipped to
// the world-space `planes`, as a polygon whose corners `to_space` has mapped.
template <typename ToSpace, typename Draw>
void ForEachClipped(const Mesh& mesh, const glm::dvec3& eye, const ToSpace& to_space,
                    const std::vector<HalfSpace>& planes, const Draw& draw) {
  const bool smooth = mesh.normals.size() == mesh.positions.size();
  for (const Triangle& t : mesh.triangles) {
    glm::dvec3 p[3], cross;
    if (!Corners(mesh, t, p, &cross)) continue;
    const bool back_face = glm::dot(cross, eye - p[0]) < 0;
    Polygon poly;
    for (int k = 0; k < 3; ++k) {
      poly[k].p = p[k];
      poly[k].normal = smooth ? mesh.normals[t[k]] : glm::normalize(cross);
      if (back_face) poly[k].normal = -poly[k].normal;
      poly[k].edge_to_next = true;
    }
    int n = 3;
    for (const HalfSpace& h : planes) {
      if (n > 0) n = Clip(h, n, &poly);
    }
    if (n < 3) continue;
    for (int k = 0; k < n; ++k) poly[k].p = to_space(poly[k].p);
    draw(poly, n, back_face);
  }
}

// Projects, clips (to `planes`, world space) and rasterises every triangle of the mesh,
// both faces: back faces as stone, front faces with the wireframe if options ask for it.
void Rasterise(const Mesh& mesh, const View& view, const std::vector<HalfSpace>& planes,
               const RenderOptions& options, SampleBuffers* buffers);

// Ink lines where the picture changes abruptly, as in a drawing: between stone and
// wall (the rim of the cut), at silhouettes (a jump in depth of more than kOutlineJump
// of the nearer depth, or against the background) and at sharp creases (normals more
// than 60 degrees apart, such as the block's edges). A sample's coverage grows with the
// number of its 8 neighbours across such a change (full at 3), which gives a smooth line
// about a pixel wide at 2 x 2 supersampling.
void AddOutlines(SampleBuffers* b);

}  // namespace cave::render
