#include "client/render/mesh_renderer.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "common/noise/perlin_noise.h"

namespace cave {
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
constexpr double kLineHalfWidth = 0.55;  // pixels
constexpr uint8_t kOutline = 150;        // line coverage of outlines, of 255
constexpr float kOutlineJump = 0.03f;    // relative depth jump that makes a silhouette
const glm::dvec3 kBackgroundTop{0.10, 0.11, 0.14};
const glm::dvec3 kBackgroundBottom{0.015, 0.015, 0.02};
// Surface grain: feature size as a fraction of the largest side (a couple of lattice
// units), how much it varies the albedo (+-), and the rock layers' thickness relative
// to the grain.
constexpr double kGrainSize = 0.012;
constexpr double kGrainContrast = 0.18;
constexpr double kStrataThickness = 6.0;
constexpr double kBlockMargin = 0.05;  // of the largest side of the bounding box
// Ambient occlusion: hemisphere radius as a fraction of the largest side of the
// bounding box (about a quarter of the cave's radius), sample count.
constexpr double kAoRadius = 0.12;
constexpr double kAoInner = 0.05;  // shortest sample, of the radius
constexpr int kAoSamples = 10;
constexpr double kAoMaxSpan = 0.08;  // largest hemisphere radius on screen, of the height
// Placement of CaveInteriorCamera, chosen by eye: the eye steps from the core along
// kStepDirection, kStepBack of the way to the wall, then to kEyeHeight of the height
// from floor to ceiling there, and looks back past the core, 23 degrees to the side (so
// the wall nearby recedes along one edge of the picture) and 2 degrees down.
const glm::dvec3 kStepDirection{-1.0, 0.0, -0.3};
constexpr double kStepBack = 0.85;
constexpr double kEyeHeight = 0.12;
const glm::dvec3 kLookDirection{0.96, -0.05, 0.79};
// The torch is held a little up and to the right of the eye (in units of the mean
// visible distance), so its light does not fall quite flat on the bumps.
const glm::dvec2 kTorchOffset{0.1, 0.08};
// Texels along the longer side of the shadow map: about one per sample along the
// image's longer side, at most kMaxShadowSize (16 MB).
constexpr int kMaxShadowSize = 2048;
constexpr int kShadowTaps = 12;
constexpr double kShadowSoftness = 0.012;  // penumbra radius, of the largest side
// Extra height allowance per unit of tap distance, so a tap on a curved wall is not
// shadowed by the wall's own bulge.
constexpr double kShadowConeBias = 0.5;
constexpr double kGoldenAngle = 2.399963229728653;  // radians; spreads spiral taps evenly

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
constexpr int kGlossSquarings = 5;  // highlight exponent 2^5 = 32
// Key light direction of the inside view (from above); the cut-away derives its own.
const glm::dvec3 kInsideSun = glm::normalize(glm::dvec3(0.3, 1.0, 0.2));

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

// The cut of RenderOptions::cutaway: the plane dot(normal, p) = offset, normal a unit
// axis toward the eye, and the half of the rock block that stays.
struct Cut {
  int axis = 2;
  glm::dvec3 normal{0.0, 0.0, 1.0};
  double offset = 0;
  glm::dvec3 block_lo{0.0}, block_hi{0.0};
};

double Clamp01(double x) {
  return std::min(1.0, std::max(0.0, x));
}

double EdgeFunction(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// The corners of `t` and its geometric normal (b - a) x (c - a), unnormalised; false if
// the triangle cannot be drawn (an index out of range, non-finite or coincident corners).
bool Corners(const Mesh& mesh, const Triangle& t, glm::dvec3 (&p)[3], glm::dvec3* cross) {
  for (int k = 0; k < 3; ++k) {
    if (t[k] >= mesh.positions.size()) return false;
    p[k] = mesh.positions[t[k]];
  }
  *cross = glm::cross(p[1] - p[0], p[2] - p[0]);
  const double length = glm::length(*cross);
  return length > 0 && std::isfinite(length);
}

// Bounding box of the drawable triangles; false (and the unit cube) if there are none.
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

Cut MakeCut(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& toward_eye) {
  Cut cut;
  cut.axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(toward_eye[i]) > std::fabs(toward_eye[cut.axis])) cut.axis = i;
  }
  cut.normal = glm::dvec3(0.0);
  cut.normal[cut.axis] = toward_eye[cut.axis] >= 0 ? 1.0 : -1.0;
  const double centre = (lo[cut.axis] + hi[cut.axis]) / 2.0;
  cut.offset = cut.normal[cut.axis] * centre;
  const glm::dvec3 size = hi - lo;
  const double margin = kBlockMargin * std::max({size.x, size.y, size.z});
  cut.block_lo = lo - margin;
  cut.block_hi = hi + margin;
  (cut.normal[cut.axis] > 0 ? cut.block_hi : cut.block_lo)[cut.axis] = centre;
  return cut;
}

glm::dvec3 Corner(const glm::dvec3& lo, const glm::dvec3& hi, int corner) {
  return {corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z};
}

double TanHalfFov(const Camera& camera) {
  return std::tan(camera.fov_degrees / 2.0 * std::numbers::pi / 180.0);
}

// Sutherland-Hodgman: clips the convex polygon poly[0, n) to `h` in place; returns the
// new corner count.
int Clip(const HalfSpace& h, int n, Polygon* poly) {
  Polygon out;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = (*poly)[i];
    const ClipVertex& b = (*poly)[(i + 1) % n];
    const double da = glm::dot(h.normal, a.p) - h.offset;
    const double db = glm::dot(h.normal, b.p) - h.offset;
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      assert(m < kMaxCorners);
      const double t = da / (da - db);
      ClipVertex& c = out[m++];
      c.p = a.p + (b.p - a.p) * t;
      c.normal = a.normal + (b.normal - a.normal) * t;
      // Leaving: the next edge runs along the clip plane. Entering: along a -> b.
      c.edge_to_next = da >= 0 ? false : a.edge_to_next;
    }
  }
  *poly = out;
  return m;
}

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

// Rasterises one clipped triangle (all depths > 0) with a strict depth test. Normals
// are interpolated perspective-correctly; edges whose corner has edge_to_next get the
// wireframe line when line_half_width > 0.
void DrawTriangle(const ClipVertex* const (&v)[3], const View& view, bool stone,
                  double line_half_width, SampleBuffers* buffers) {
  glm::dvec2 s[3];
  double inv_depth[3];
  for (int i = 0; i < 3; ++i) {
    inv_depth[i] = 1.0 / v[i]->p.z;
    s[i] = {view.centre_x + v[i]->p.x * inv_depth[i] * view.focal,
            view.centre_y - v[i]->p.y * inv_depth[i] * view.focal};
  }
  double area = EdgeFunction(s[0], s[1], s[2]);
  if (!(std::fabs(area) > 1e-12)) return;  // also rejects NaN
  const double sign = area > 0 ? 1.0 : -1.0;
  area = std::fabs(area);
  // Edge k runs from corner k + 1 to k + 2, opposite corner k. Its edge function, made
  // positive inside, is w = dx * x + dy * y + c; its screen length turns w into a
  // distance in samples; w * weight[k] is corner k's perspective-correct barycentric
  // weight before normalisation.
  double dx[3], dy[3], c[3], weight[3], edge_length[3];
  bool edge_wire[3];
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2& a = s[(k + 1) % 3];
    const glm::dvec2 e = s[(k + 2) % 3] - a;
    dx[k] = -sign * e.y;
    dy[k] = sign * e.x;
    c[k] = sign * (e.y * a.x - e.x * a.y);
    weight[k] = inv_depth[k] / area;
    edge_length[k] = glm::length(e);
    edge_wire[k] = line_half_width > 0 && v[(k + 1) % 3]->edge_to_next && edge_length[k] > 0;
  }
  const double min_x = std::min({s[0].x, s[1].x, s[2].x});
  const double max_x = std::max({s[0].x, s[1].x, s[2].x});
  const double min_y = std::min({s[0].y, s[1].y, s[2].y});
  const double max_y = std::max({s[0].y, s[1].y, s[2].y});
  if (max_x < 0 || max_y < 0 || min_x > buffers->width || min_y > buffers->height) return;
  const int x0 = static_cast<int>(std::max(0.0, std::floor(min_x - 0.5)));
  const int y0 = static_cast<int>(std::max(0.0, std::floor(min_y - 0.5)));
  const int x1 = static_cast<int>(std::min<double>(buffers->width - 1, std::ceil(max_x)));
  const int y1 = static_cast<int>(std::min<double>(buffers->height - 1, std::ceil(max_y)));
  for (int y = y0; y <= y1; ++y) {
    const double row[3] = {dy[0] * (y + 0.5) + c[0], dy[1] * (y + 0.5) + c[1],
                           dy[2] * (y + 0.5) + c[2]};
    for (int x = x0; x <= x1; ++x) {
      const double w[3] = {dx[0] * (x + 0.5) + row[0], dx[1] * (x + 0.5) + row[1],
                           dx[2] * (x + 0.5) + row[2]};
      if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
      double q[3], q_sum = 0;
      for (int k = 0; k < 3; ++k) q_sum += q[k] = w[k] * weight[k];
      const double depth = 1.0 / q_sum;
      const size_t index = buffers->Index(x, y);
      if (!(depth < buffers->depth[index])) continue;
      glm::dvec3 normal(0.0);
      for (int k = 0; k < 3; ++k) normal += v[k]->normal * (q[k] / q_sum);
      const double length = glm::length(normal);
      double line = 0;
      for (int k = 0; k < 3; ++k) {
        if (edge_wire[k]) {
          line = std::max(line, Clamp01(line_half_width + 0.5 - w[k] / edge_length[k]));
        }
      }
      buffers->depth[index] = static_cast<float>(depth);
      buffers->normal[index] = glm::vec3(length > 0 ? normal / length : v[0]->normal);
      buffers->line[index] = static_cast<uint8_t>(line * 255.0 + 0.5);
      buffers->stone[index] = stone;
    }
  }
}

// Projects, clips and rasterises every triangle of the mesh, both faces.
void Rasterise(const Mesh& mesh, const View& view, const std::vector<HalfSpace>& planes,
               const RenderOptions& options, SampleBuffers* buffers) {
  const double line_half_width = options.wireframe ? kLineHalfWidth * options.supersampling : 0.0;
  const auto to_view = [&view](const glm::dvec3& p) { return view.ToView(p); };
  ForEachClipped(mesh, view.eye, to_view, planes, [&](const Polygon& poly, int n, bool back_face) {
    // Fan (0, i, i + 1); only the polygon's own edges are mesh edges.
    for (int i = 1; i + 1 < n; ++i) {
      ClipVertex first = poly[0], last = poly[i + 1];
      first.edge_to_next = i == 1 && poly[0].edge_to_next;
      last.edge_to_next = i + 2 == n && poly[n - 1].edge_to_next;
      const ClipVertex* const fan[3] = {&first, &poly[i], &last};
      DrawTriangle(fan, view, back_face, back_face ? 0.0 : line_half_width, buffers);
    }
  });
}

bool InsideBox(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi) {
  return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
}

// Puts the rock block of the cut-away view in front of every sample where the ray
// enters it through stone: through one of its outer faces, or through the cut where
// the first wall behind it shows its back (the mesh being closed, the cut point is
// then in the rock) or nothing. Precondition: the eye is outside the block.
void AddBlock(const Cut& cut, const View& view, SampleBuffers* buffers) {
  for (int y = 0; y < buffers->height; ++y) {
    for (int x = 0; x < buffers->width; ++x) {
      const glm::dvec3 ray = view.Ray(x + 0.5, y + 0.5);
      double enter = 0, leave = std::numeric_limits<double>::infinity();
      glm::dvec3 face(0.0);
      bool hit = true;
      for (int i = 0; i < 3 && hit; ++i) {
        if (ray[i] == 0) {
          hit = view.eye[i] >= cut.block_lo[i] && view.eye[i] <= cut.block_hi[i];
          continue;
        }
        const double t_lo = (cut.block_lo[i] - view.eye[i]) / ray[i];
        const double t_hi = (cut.block_hi[i] - view.eye[i]) / ray[i];
        const double near = std::min(t_lo, t_hi);
        if (near > enter) {
          enter = near;
          face = glm::dvec3(0.0);
          face[i] = ray[i] > 0 ? -1.0 : 1.0;
        }
        leave = std::min(leave, std::max(t_lo, t_hi));
        hit = enter <= leave;
      }
      if (!hit || !(enter > 0)) continue;
      const size_t index = buffers->Index(x, y);
      const bool through_cut = face == cut.normal;
      if (through_cut && !std::isinf(buffers->depth[index]) && !buffers->stone[index]) continue;
      buffers->depth[index] = static_cast<float>(enter);
      buffers->normal[index] = glm::vec3(face);
      buffers->line[index] = 0;
      buffers->stone[index] = 1;
    }
  }
}

// Ink lines where the picture changes abruptly, as in a drawing: between stone and
// wall (the rim of the cut), at silhouettes (a jump in depth of more than kOutlineJump
// of the nearer depth, or against the background) and at sharp creases (normals more
// than 60 degrees apart, such as the block's edges). A sample's coverage grows with the
// number of its 8 neighbours across such a change (full at 3), which gives a smooth line
// about a pixel wide at 2 x 2 supersampling.
void AddOutlines(SampleBuffers* b) {
  std::vector<uint8_t> count(b->line.size(), 0);
  const auto differ = [b](size_t i, size_t j) {
    const float di = b->depth[i], dj = b->depth[j];
    if (std::isinf(di) || std::isinf(dj)) return std::isinf(di) != std::isinf(dj);
    return b->stone[i] != b->stone[j] || std::fabs(di - dj) > kOutlineJump * std::min(di, dj) ||
           glm::dot(b->normal[i], b->normal[j]) < 0.5f;
  };
  for (int y = 0; y < b->height; ++y) {
    for (int x = 0; x < b->width; ++x) {
      const size_t i = b->Index(x, y);
      // Each neighbour pair once: the right one and the three below.
      constexpr int kPairs[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
      for (const auto& d : kPairs) {
        const int xx = x + d[0], yy = y + d[1];
        if (xx < 0 || xx >= b->width || yy >= b->height) continue;
        const size_t j = b->Index(xx, yy);
        if (differ(i, j)) ++count[i], ++count[j];
      }
    }
  }
  for (size_t i = 0; i < count.size(); ++i) {
    if (count[i] == 0 || std::isinf(b->depth[i])) continue;
    const uint8_t coverage = static_cast<uint8_t>(kOutline * std::min(3, int{count[i]}) / 3);
    b->line[i] = std::max(b->line[i], coverage);
  }
}

// Depth map of the mesh seen from a directional light, for shadows.
struct ShadowMap {
  // Golden-angle spiral over the unit disk, even in area.
  static inline const std::array<glm::dvec2, kShadowTaps> kTaps = [] {
    std::array<glm::dvec2, kShadowTaps> taps;
    for (int i = 0; i < kShadowTaps; ++i) {
      const double r = std::sqrt((i + 0.5) / kShadowTaps), phi = kGoldenAngle * i;
      taps[i] = {r * std::cos(phi), r * std::sin(phi)};
    }
    return taps;
  }();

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
      const int iu = static_cast<int>(std::floor(u + du)),
                iv = static_cast<int>(std::floor(v + dv));
      lit += iu < 0 || iv < 0 || iu >= size_u || iv >= size_v ||
             height[static_cast<size_t>(iv) * size_u + iu] <=
                 h + du * slope_u + dv * slope_v + kShadowConeBias * r * texel;
    }
    return static_cast<double>(lit) / kShadowTaps;
  }
};

// Orthographic depth rasterisation of the mesh (clipped by `planes`) seen from
// `toward_light`, covering the box lo..hi with `size` texels along the longer side.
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

// Per-pixel shading terms, computed once for the sample nearest the pixel's centre: the
// ambient visibility `open`, the share of the key light `lit` (1 without shadows), and
// the albedo factor `grain` of that sample's material `stone`.
struct PixelTerms {
  std::vector<float> open, lit, grain;
  std::vector<uint8_t> stone;
};

struct TermParams {
  double ao_radius = 1;
  const ShadowMap* shadows = nullptr;  // null: no shadows
  double softness = 0;                 // penumbra radius
  const PerlinNoise* noise = nullptr;
  double grain_frequency = 1;  // per unit length: 1 / (kGrainSize * scale)
};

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

// Ambient visibility is screen-space ambient occlusion (after Mittring 2007, with the
// range check of later variants): the share of kAoSamples points in the hemisphere of
// `ao_radius` above the surface that the depth buffer does not hide. Both terms turn
// their sample patterns by one of 16 angles in a 4 x 4 ordered-dither tile, and a 4 x 4
// blur that skips pixels at a different depth averages the tile out: deterministic, no
// noise, no halos across silhouettes.
PixelTerms ComputePixelTerms(const SampleBuffers& b, const View& view, int ss, int width,
                             int height, const TermParams& params) {
  const double ao_radius = params.ao_radius;
  // Golden-angle spiral over the hemisphere down to 10 degrees above the surface, with
  // lengths spaced geometrically over [kAoInner, 1] so that both the crevices and the
  // hollow of the whole cave darken (3 is coprime to 10: every length occurs once).
  static_assert(kAoSamples == 10);
  std::array<glm::dvec3, kAoSamples> kernel;
  for (int i = 0; i < kAoSamples; ++i) {
    const double z = 1.0 - 0.83 * (i + 0.5) / kAoSamples;
    const double r = std::sqrt(1.0 - z * z), phi = kGoldenAngle * i;
    const double length = std::pow(kAoInner, ((i * 3) % kAoSamples) / (kAoSamples - 1.0));
    kernel[i] = glm::dvec3(r * std::cos(phi), r * std::sin(phi), z) * length;
  }
  constexpr int kDither[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
  std::array<glm::dvec2, 16> turns;  // (cos, sin) of the 16 angles
  for (int i = 0; i < 16; ++i) {
    turns[i] = {std::cos(i * std::numbers::pi / 8.0), std::sin(i * std::numbers::pi / 8.0)};
  }
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<float> depth(pixels);  // of the sample nearest each pixel's centre
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      depth[static_cast<size_t>(y) * width + x] =
          b.depth[b.Index(x * ss + ss / 2, y * ss + ss / 2)];
    }
  }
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
      raw.open[pixel] = static_cast<float>(1.0 - hidden / kAoSamples);
    }
  }
  // The 4 x 4 blur (offsets -2..1), over the neighbours within 2% of the pixel's depth.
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

// Distance along the unit `direction` from `origin` to the first drawable triangle of
// the mesh, either face (Moller-Trumbore); +infinity if none is hit.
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

}  // namespace

Camera CutawayCamera(const Mesh& mesh) {
  glm::dvec3 lo, hi;
  Bounds(mesh, &lo, &hi);
  Camera camera;
  camera.fov_degrees = 45.0;
  // 22 degrees to the right of +z and 35 above: +z stays the axis nearest the eye, so
  // the cut is the plane z = centre, seen at an angle, and three faces of the block show.
  const glm::dvec3 back = glm::normalize(glm::dvec3(0.527, 0.574, 0.627));
  const Cut cut = MakeCut(lo, hi, back);
  camera.target = (cut.block_lo + cut.block_hi) / 2.0;
  const glm::dvec3 right = glm::normalize(glm::cross(-back, camera.up));
  const glm::dvec3 up = glm::cross(right, -back);
  // Nearest distance at which every corner of the block is inside the vertical field
  // of view (and so the horizontal one of any image at least as wide as high).
  const double tan_half = TanHalfFov(camera);
  double distance = 1e-6;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c = Corner(cut.block_lo, cut.block_hi, corner) - camera.target;
    const double off_axis = std::max(std::fabs(glm::dot(c, right)), std::fabs(glm::dot(c, up)));
    distance = std::max(distance, glm::dot(c, back) + off_axis / tan_half);
  }
  camera.eye = camera.target + back * (1.02 * distance);
  return camera;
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

Image RenderMesh(const Mesh& mesh, const RenderOptions& options) {
  assert(options.width >= 1 && options.width <= 16384);
  assert(options.height >= 1 && options.height <= 16384);
  assert(options.supersampling >= 1 && options.supersampling <= 4);
  assert(options.camera.fov_degrees > 0 && options.camera.fov_degrees < 180);
  const int ss = options.supersampling;
  SampleBuffers buffers;
  buffers.width = options.width * ss;
  buffers.height = options.height * ss;
  const size_t samples = static_cast<size_t>(buffers.width) * static_cast<size_t>(buffers.height);
  buffers.depth.assign(samples, std::numeric_limits<float>::infinity());
  buffers.normal.resize(samples);
  buffers.line.resize(samples);
  buffers.stone.resize(samples);

  const Camera& camera = options.camera;
  const glm::dvec3 ahead = camera.target - camera.eye;
  const glm::dvec3 side = glm::cross(ahead, camera.up);
  const bool camera_ok = std::isfinite(glm::length(ahead) + glm::length(side)) &&
                         glm::length(ahead) > 0 &&
                         glm::length(side) > 1e-12 * glm::length(ahead) * glm::length(camera.up);
  glm::dvec3 lo, hi;
  const bool drawable = Bounds(mesh, &lo, &hi);
  const glm::dvec3 size = hi - lo;
  const double scale = std::max({size.x, size.y, size.z});
  const Look look = options.cutaway ? kCutawayLook : kInsideLook;
  Lighting lighting;
  lighting.look = look;
  lighting.eye = camera.eye;
  lighting.sun = kInsideSun;
  lighting.y_low = lo.y;
  lighting.y_span = std::max(size.y, 1e-9);
  View view;
  ShadowMap shadow_map;
  const Cut cut = MakeCut(lo, hi, -ahead);
  if (camera_ok && drawable) {
    view.eye = camera.eye;
    view.forward = glm::normalize(ahead);
    view.right = glm::normalize(side);
    view.up = glm::cross(view.right, view.forward);
    view.focal = buffers.height / 2.0 / TanHalfFov(camera);
    view.centre_x = buffers.width / 2.0;
    view.centre_y = buffers.height / 2.0;
    // The near plane scales with the scene, so tiny and huge meshes both work.
    std::vector<HalfSpace> planes = {
        {view.forward, glm::dot(view.forward, view.eye) + 1e-4 * glm::length(size)}};
    if (options.cutaway) {
      const std::vector<HalfSpace> keep = {{-cut.normal, -cut.offset}};  // the far side
      planes.push_back(keep[0]);
      // The key light comes from above, from the eye's side of the cut and a little from
      // the right, so it falls in through the cut at an angle and the rim casts shadows.
      lighting.sun = glm::normalize(-view.forward + glm::dvec3(0, 0.4, 0) + 0.1 * view.right);
      lighting.cut = &cut;
      shadow_map = MakeShadowMap(mesh, lighting.sun, keep, cut.block_lo, cut.block_hi,
                                 std::min(kMaxShadowSize, std::max(buffers.width, buffers.height)));
    }
    Rasterise(mesh, view, planes, options, &buffers);
    if (options.cutaway && !InsideBox(camera.eye, cut.block_lo, cut.block_hi)) {
      AddBlock(cut, view, &buffers);
    }
    AddOutlines(&buffers);
  }

  // Light the visible samples, the torch and darkening scaled to their distances.
  double nearest = std::numeric_limits<double>::infinity(), farthest = 0, sum = 0;
  size_t visible = 0;
  for (int y = 0; y < buffers.height; ++y) {
    for (int x = 0; x < buffers.width; ++x) {
      const size_t i = buffers.Index(x, y);
      if (std::isinf(buffers.depth[i])) continue;
      const double distance = glm::length(view.Ray(x + 0.5, y + 0.5)) * buffers.depth[i];
      nearest = std::min(nearest, distance);
      farthest = std::max(farthest, distance);
      sum += distance;
      ++visible;
    }
  }
  const double mean_distance = visible > 0 ? sum / visible : 1.0;
  lighting.torch_reach = look.torch_reach * mean_distance;
  lighting.torch =
      view.eye + (view.right * kTorchOffset.x + view.up * kTorchOffset.y) * mean_distance;
  if (lighting.cut) {
    lighting.fog_span = std::max(size[cut.axis] / 2.0, 1e-9);
    lighting.fog_max = look.fog_max;
  } else {
    lighting.fog_near = nearest;
    lighting.fog_span = std::max(farthest - nearest, 1e-9);
    lighting.fog_max =
        look.fog_max * std::min(1.0, 3.0 * lighting.fog_span / std::max(farthest, 1e-9));
  }

  const PerlinNoise noise(1);
  TermParams params;
  params.ao_radius = kAoRadius * scale;
  params.shadows = lighting.cut ? &shadow_map : nullptr;
  params.softness = kShadowSoftness * scale;
  params.noise = &noise;
  params.grain_frequency = 1.0 / (kGrainSize * scale);
  const PixelTerms terms =
      ComputePixelTerms(buffers, view, ss, options.width, options.height, params);
  Image image(options.width, options.height);
  for (int y = 0; y < options.height; ++y) {
    for (int x = 0; x < options.width; ++x) {
      const size_t pixel = static_cast<size_t>(y) * options.width + x;
      // A pixel inside one surface (one material, no line, depths within 1%) is lit once
      // at its centre with its samples' mean depth and normal: a quarter of the lighting
      // work at 2 x 2 supersampling, with edges and lines still supersampled.
      const size_t first = buffers.Index(x * ss, y * ss);
      double depth_sum = 0, depth_min = std::numeric_limits<double>::infinity(), depth_max = 0;
      glm::dvec3 normal_sum(0.0);
      bool uniform = true;
      for (int j = 0; j < ss && uniform; ++j) {
        for (int k = 0; k < ss && uniform; ++k) {
          const size_t i = buffers.Index(x * ss + k, y * ss + j);
          const double d = buffers.depth[i];
          uniform =
              !std::isinf(d) && buffers.line[i] == 0 && buffers.stone[i] == buffers.stone[first];
          depth_sum += d;
          depth_min = std::min(depth_min, d);
          depth_max = std::max(depth_max, d);
          normal_sum += glm::dvec3(buffers.normal[i]);
        }
      }
      glm::dvec3 colour(0.0);
      if (uniform && depth_max <= 1.01 * depth_min && glm::length(normal_sum) > 0) {
        const glm::dvec3 ray = view.Ray((x + 0.5) * ss, (y + 0.5) * ss);
        colour =
            Shade(lighting, view.eye + ray * (depth_sum / (ss * ss)), glm::normalize(normal_sum),
                  buffers.stone[first] != 0, terms.open[pixel], terms.lit[pixel],
                  buffers.stone[first] == terms.stone[pixel] ? terms.grain[pixel] : 1.0, 0.0);
      } else {
        for (int j = 0; j < ss; ++j) {
          const int sy = y * ss + j;
          for (int k = 0; k < ss; ++k) {
            const int sx = x * ss + k;
            const size_t i = buffers.Index(sx, sy);
            if (std::isinf(buffers.depth[i])) {
              colour += Background((sy + 0.5) / buffers.height);
              continue;
            }
            colour += Shade(
                lighting, view.eye + view.Ray(sx + 0.5, sy + 0.5) * double(buffers.depth[i]),
                glm::dvec3(buffers.normal[i]), buffers.stone[i] != 0, terms.open[pixel],
                terms.lit[pixel], buffers.stone[i] == terms.stone[pixel] ? terms.grain[pixel] : 1.0,
                buffers.line[i] / 255.0);
          }
        }
        colour /= ss * ss;
      }
      image.At(x, y) = {Encode(colour.r, look.exposure), Encode(colour.g, look.exposure),
                        Encode(colour.b, look.exposure)};
    }
  }
  return image;
}

RenderOptions RegionViewOptions(const Mesh& mesh, const glm::dvec3& inside) {
  RenderOptions options;
  options.camera = CaveInteriorCamera(mesh, inside);
  options.cutaway = false;
  return options;
}

}  // namespace cave
