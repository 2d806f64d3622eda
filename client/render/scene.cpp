#include "client/render/scene.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "client/render/cutaway_block.h"

namespace cave {
namespace render {

bool Corners(const Mesh& mesh, const Triangle& t, glm::dvec3 (&p)[3], glm::dvec3* cross) {
  for (int k = 0; k < 3; ++k) {
    if (t[k] >= mesh.positions.size()) return false;
    p[k] = mesh.positions[t[k]];
  }
  *cross = glm::cross(p[1] - p[0], p[2] - p[0]);
  const double length = glm::length(*cross);
  return length > 0 && std::isfinite(length);
}

bool Bounds(const Mesh& mesh, glm::dvec3* lo, glm::dvec3* hi) {
  *lo = glm::dvec3(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const Triangle& t : mesh.triangles) {
    glm::dvec3 p[3], cross;
    if (!Corners(mesh, t, p, &cross)) continue;
    for (const glm::dvec3& q : p) {
      *lo = glm::min(*lo, q);
      *hi = glm::max(*hi, q);
    }
  }
  if (lo->x <= hi->x) return true;
  *lo = glm::dvec3(0.0);
  *hi = glm::dvec3(1.0);
  return false;
}

glm::dvec3 Corner(const glm::dvec3& lo, const glm::dvec3& hi, int corner) {
  return {corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z};
}

double TanHalfFov(const Camera& camera) {
  return std::tan(camera.fov_degrees / 2.0 * std::numbers::pi / 180.0);
}

bool InsideBox(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi) {
  return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
}

double FirstHit(const Mesh& mesh, const glm::dvec3& origin, const glm::dvec3& direction) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Triangle& t : mesh.triangles) {
    glm::dvec3 p[3], cross;
    if (!Corners(mesh, t, p, &cross)) continue;
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::dvec3 h = glm::cross(direction, e2);
    const double det = glm::dot(e1, h);
    if (!(std::fabs(det) > 0)) continue;
    const glm::dvec3 s = origin - p[0];
    const double u = glm::dot(s, h) / det;
    if (u < 0 || u > 1) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(direction, q) / det;
    if (v < 0 || u + v > 1) continue;
    const double distance = glm::dot(e2, q) / det;
    if (distance > 0) nearest = std::min(nearest, distance);
  }
  return nearest;
}

bool CameraUsable(const Camera& camera) {
  const glm::dvec3 ahead = camera.target - camera.eye;
  const glm::dvec3 side = glm::cross(ahead, camera.up);
  return std::isfinite(glm::length(ahead) + glm::length(side)) && glm::length(ahead) > 0 &&
         glm::length(side) > 1e-12 * glm::length(ahead) * glm::length(camera.up);
}

View MakeView(const Camera& camera, int width, int height) {
  const glm::dvec3 ahead = camera.target - camera.eye;
  const glm::dvec3 side = glm::cross(ahead, camera.up);
  View view;
  view.eye = camera.eye;
  view.forward = glm::normalize(ahead);
  view.right = glm::normalize(side);
  view.up = glm::cross(view.right, view.forward);
  view.focal = height / 2.0 / TanHalfFov(camera);
  view.centre_x = width / 2.0;
  view.centre_y = height / 2.0;
  return view;
}

}  // namespace render

namespace {

// Placement of CaveInteriorCamera, chosen by eye: the eye steps from the core along
// kStepDirection, kStepBack of the way to the wall, then to kEyeHeight of the height
// from floor to ceiling there, and looks back past the core, 23 degrees to the side (so
// the wall nearby recedes along one edge of the picture) and 2 degrees down.
const glm::dvec3 kStepDirection{-1.0, 0.0, -0.3};
constexpr double kStepBack = 0.85;
constexpr double kEyeHeight = 0.12;
const glm::dvec3 kLookDirection{0.96, -0.05, 0.79};

}  // namespace

using render::Bounds;
using render::Corner;
using render::Cut;
using render::FirstHit;
using render::MakeCut;
using render::TanHalfFov;

namespace {

// A 45 degree camera looking along -back at the box [lo, hi] from the nearest distance at
// which every corner of the box is inside the vertical field of view (and so the
// horizontal one of any image at least as wide as high).
Camera FrameBox(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& back) {
  Camera camera;
  camera.fov_degrees = 45.0;
  camera.target = (lo + hi) / 2.0;
  const glm::dvec3 right = glm::normalize(glm::cross(-back, camera.up));
  const glm::dvec3 up = glm::cross(right, -back);
  const double tan_half = TanHalfFov(camera);
  double distance = 1e-6;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c = Corner(lo, hi, corner) - camera.target;
    const double off_axis = std::max(std::fabs(glm::dot(c, right)), std::fabs(glm::dot(c, up)));
    distance = std::max(distance, glm::dot(c, back) + off_axis / tan_half);
  }
  camera.eye = camera.target + back * (1.02 * distance);
  return camera;
}

// 22 degrees to the right of +z and 35 above: +z stays the axis nearest the eye, so the
// cut is the plane z = centre, seen at an angle, and three faces of the block show.
const glm::dvec3 kCutawayBack = glm::normalize(glm::dvec3(0.527, 0.574, 0.627));

}  // namespace

Camera CutawayCamera(const Mesh& mesh) {
  glm::dvec3 lo, hi;
  Bounds(mesh, &lo, &hi);
  const Cut cut = MakeCut(lo, hi, kCutawayBack);
  return FrameBox(cut.block_lo, cut.block_hi, kCutawayBack);
}

Camera OverviewCamera(const Mesh& mesh) {
  glm::dvec3 lo, hi;
  Bounds(mesh, &lo, &hi);
  return FrameBox(lo, hi, kCutawayBack);
}

Camera InsideCamera(const glm::dvec3& eye, const glm::dvec3& look_dir) {
  Camera camera;
  camera.fov_degrees = 85.0;
  camera.eye = eye;
  const glm::dvec3 forward = glm::normalize(look_dir);
  camera.target = eye + forward;
  camera.up = std::fabs(forward.y) > 0.99 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
  return camera;
}

Camera CaveInteriorCamera(const Mesh& mesh, const glm::dvec3& core) {
  const glm::dvec3 back = glm::normalize(kStepDirection), up(0.0, 1.0, 0.0);
  const double to_wall = FirstHit(mesh, core, back);
  if (std::isinf(to_wall)) return InsideCamera(core, kLookDirection);
  // The segments core -> spot -> eye end before the first walls hit: they are in air.
  const glm::dvec3 spot = core + back * (kStepBack * to_wall);
  const double floor = FirstHit(mesh, spot, -up), ceiling = FirstHit(mesh, spot, up);
  glm::dvec3 eye = spot;
  if (std::isfinite(floor) && std::isfinite(ceiling)) {
    eye += up * (kEyeHeight * (floor + ceiling) - floor);
  }
  return InsideCamera(eye, kLookDirection);
}

}  // namespace cave
