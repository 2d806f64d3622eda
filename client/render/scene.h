// The scene of the mesh renderer (mesh_renderer.h), the stage every other one builds
// on: the view (camera basis and projection onto the sample grid), half-spaces for
// clipping, the bounds of the drawable triangles, and ray casting against the mesh
// (which places CaveInteriorCamera). The camera functions of mesh_renderer.h are
// defined in scene.cpp.
//
// Internal to client/render. Thread safety: pure functions and plain values.
#pragma once

#include <algorithm>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "client/render/mesh_renderer.h"
#include "common/mesh/mesh.h"

namespace cave::render {

constexpr double kGoldenAngle = 2.399963229728653;  // radians; spreads spiral taps evenly

// View-space basis and projection onto the sample grid.
struct View {
  glm::dvec3 eye{0.0}, right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0}, forward{0.0, 0.0, 1.0};
  double focal = 0;  // samples per unit of x / depth
  double centre_x = 0, centre_y = 0;

  glm::dvec3 ToViewDirection(const glm::dvec3& d) const {
    return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, forward)};
  }
  glm::dvec3 ToView(const glm::dvec3& p) const { return ToViewDirection(p - eye); }
  // The world direction through sample position (sx, sy) that advances one unit of depth.
  glm::dvec3 Ray(double sx, double sy) const {
    return right * ((sx - centre_x) / focal) + up * ((centre_y - sy) / focal) + forward;
  }
};

// The half-space dot(normal, p) >= offset.
struct HalfSpace {
  glm::dvec3 normal;
  double offset = 0;
};

// x clamped to [0, 1].
inline double Clamp01(double x) {
  return std::min(1.0, std::max(0.0, x));
}

// The corners of `t` and its geometric normal (b - a) x (c - a), unnormalised; false if
// the triangle cannot be drawn (an index out of range, non-finite or coincident corners).
bool Corners(const Mesh& mesh, const Triangle& t, glm::dvec3 (&p)[3], glm::dvec3* cross);

// Bounding box of the drawable triangles; false (and the unit cube) if there are none.
bool Bounds(const Mesh& mesh, glm::dvec3* lo, glm::dvec3* hi);

// Corner `corner` (bits x, y, z) of the box lo..hi.
glm::dvec3 Corner(const glm::dvec3& lo, const glm::dvec3& hi, int corner);

// tan(fov / 2) of the camera's vertical field of view.
double TanHalfFov(const Camera& camera);

// True if p lies in the closed box lo..hi.
bool InsideBox(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi);

// Distance along the unit `direction` from `origin` to the first drawable triangle of
// the mesh, either face (Moller-Trumbore); +infinity if none is hit.
double FirstHit(const Mesh& mesh, const glm::dvec3& origin, const glm::dvec3& direction);

// True if the camera defines a view: finite, eye != target, and up not parallel to the
// view direction.
bool CameraUsable(const Camera& camera);

// The view of a usable camera onto a grid of width x height samples.
View MakeView(const Camera& camera, int width, int height);

}  // namespace cave::render
