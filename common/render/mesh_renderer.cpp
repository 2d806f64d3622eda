#include "common/render/mesh_renderer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace cave {
namespace {

// Look constants, chosen by eye on bumpy spheres and lattice caves (linear RGB; the
// image is gamma encoded at the end).
const glm::dvec3 kRockLow{0.42, 0.32, 0.23};   // albedo at the bottom of the scene
const glm::dvec3 kRockHigh{0.56, 0.50, 0.43};  // ... and at the top
const glm::dvec3 kBackFace{0.16, 0.05, 0.04};  // rock side, when back faces are drawn
const glm::dvec3 kKeyDirection = glm::normalize(glm::dvec3(0.45, 0.80, 0.40));
constexpr double kKeyWrap = 0.25;
const glm::dvec3 kKeyColour{0.95, 0.78, 0.58};   // warm, like a lamp
const glm::dvec3 kHeadColour{0.38, 0.38, 0.40};  // neutral fill from the eye
const glm::dvec3 kSkyAmbient{0.10, 0.11, 0.13};
const glm::dvec3 kGroundAmbient{0.04, 0.035, 0.03};
const glm::dvec3 kFogColour{0.015, 0.017, 0.022};  // distance darkens toward this
constexpr double kFogMax = 0.80;                   // at the far end of the scene
const glm::dvec3 kLineColour{0.015, 0.012, 0.010};
constexpr double kLineOpacity = 0.85;
constexpr double kLineHalfWidth = 0.55;  // pixels
// Depth unsharp masking (below): blur radius as a fraction of the image height, gain on
// the relative depth difference, and the darkest it may make a sample.
constexpr double kHollowRadius = 0.02;
constexpr double kHollowGain = 6.0;
constexpr double kHollowFloor = 0.35;
const glm::dvec3 kBackgroundTop{0.10, 0.11, 0.14};
const glm::dvec3 kBackgroundBottom{0.015, 0.015, 0.02};

// View-space basis and projection onto the sample grid.
struct View {
  glm::dvec3 eye{0.0}, right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0}, forward{0.0, 0.0, 1.0};
  double focal = 0;  // samples per unit of x / depth
  double centre_x = 0, centre_y = 0;

  glm::dvec3 ToView(const glm::dvec3& p) const {
    const glm::dvec3 rel = p - eye;
    return {glm::dot(rel, right), glm::dot(rel, up), glm::dot(rel, forward)};
  }
  // The world point at `depth` behind sample position (sx, sy).
  glm::dvec3 Unproject(double sx, double sy, double depth) const {
    return eye + right * ((sx - centre_x) / focal * depth) +
           up * ((centre_y - sy) / focal * depth) + forward * depth;
  }
};

// A polygon corner during clipping; `view` is (right, up, depth).
struct ClipVertex {
  glm::dvec3 view, normal;
  bool edge_to_next = true;  // the edge to the next corner lies on a mesh edge
};

// What the rasteriser leaves per sample; lighting runs afterwards on the visible
// samples only, once the visible distance range (for the darkening) is known.
struct SampleBuffers {
  int width = 0, height = 0;
  std::vector<float> depth;        // view depth; +infinity where nothing was drawn
  std::vector<glm::vec3> normal;   // unit, toward the eye's side for back faces
  std::vector<uint8_t> line;       // wireframe coverage, 0..255
  std::vector<uint8_t> back_face;  // 1 where a back face won
};

double Clamp01(double x) {
  return std::min(1.0, std::max(0.0, x));
}

bool Finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

double EdgeFunction(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// Rasterises one clipped triangle (all depths > 0) with a strict depth test. Normals
// are interpolated perspective-correctly; edges whose corner has edge_to_next get the
// wireframe line when line_half_width > 0.
void DrawTriangle(const ClipVertex* const (&v)[3], const View& view, bool back_face,
                  double line_half_width, SampleBuffers* buffers) {
  glm::dvec2 s[3];
  double inv_depth[3];
  for (int i = 0; i < 3; ++i) {
    inv_depth[i] = 1.0 / v[i]->view.z;
    s[i] = {view.centre_x + v[i]->view.x * inv_depth[i] * view.focal,
            view.centre_y - v[i]->view.y * inv_depth[i] * view.focal};
  }
  double area = EdgeFunction(s[0], s[1], s[2]);
  if (!(std::fabs(area) > 1e-12)) return;  // also rejects NaN
  const double sign = area > 0 ? 1.0 : -1.0;
  area = std::fabs(area);
  // Edge k is opposite corner k; its screen length turns the edge function into a
  // distance in samples.
  double edge_length[3];
  bool edge_wire[3];
  for (int k = 0; k < 3; ++k) {
    edge_length[k] = glm::length(s[(k + 2) % 3] - s[(k + 1) % 3]);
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
    for (int x = x0; x <= x1; ++x) {
      const glm::dvec2 p(x + 0.5, y + 0.5);
      const double w[3] = {sign * EdgeFunction(s[1], s[2], p), sign * EdgeFunction(s[2], s[0], p),
                           sign * EdgeFunction(s[0], s[1], p)};
      if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
      double q[3], q_sum = 0;
      for (int k = 0; k < 3; ++k) q_sum += q[k] = w[k] / area * inv_depth[k];
      const double depth = 1.0 / q_sum;
      const size_t index =
          static_cast<size_t>(y) * static_cast<size_t>(buffers->width) + static_cast<size_t>(x);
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
      buffers->back_face[index] = back_face;
    }
  }
}

// Sutherland-Hodgman against depth >= plane: a triangle becomes at most a quad.
int ClipToDepth(const ClipVertex (&in)[3], double plane, ClipVertex (&out)[4]) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % 3];
    const bool a_in = a.view.z >= plane, b_in = b.view.z >= plane;
    if (a_in) out[n++] = a;
    if (a_in != b_in) {
      const double t = (plane - a.view.z) / (b.view.z - a.view.z);
      ClipVertex c;
      c.view = a.view + (b.view - a.view) * t;
      c.view.z = plane;
      c.normal = a.normal + (b.normal - a.normal) * t;
      // Leaving: the next edge runs along the clip plane. Entering: along a -> b.
      c.edge_to_next = a_in ? false : a.edge_to_next;
      out[n++] = c;
    }
  }
  return n;
}

// Projects, culls, clips and rasterises every triangle of the mesh.
void Rasterise(const Mesh& mesh, const View& view, double clip_plane, const RenderOptions& options,
               SampleBuffers* buffers) {
  const bool smooth = mesh.normals.size() == mesh.positions.size();
  const double line_half_width = options.wireframe ? kLineHalfWidth * options.supersampling : 0.0;
  for (const Triangle& t : mesh.triangles) {
    if (t[0] >= mesh.positions.size() || t[1] >= mesh.positions.size() ||
        t[2] >= mesh.positions.size()) {
      continue;
    }
    const glm::dvec3& a = mesh.positions[t[0]];
    const glm::dvec3 cross = glm::cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a);
    const double cross_length = glm::length(cross);
    if (!(cross_length > 0) || !std::isfinite(cross_length)) continue;
    const bool back_face = glm::dot(cross, view.eye - a) < 0;
    if (back_face && options.cull_back_faces) continue;
    ClipVertex corner[3];
    for (int k = 0; k < 3; ++k) {
      corner[k].view = view.ToView(mesh.positions[t[k]]);
      corner[k].normal = smooth ? mesh.normals[t[k]] : cross / cross_length;
      if (back_face) corner[k].normal = -corner[k].normal;
    }
    if (corner[0].view.z < clip_plane && corner[1].view.z < clip_plane &&
        corner[2].view.z < clip_plane) {
      continue;
    }
    ClipVertex polygon[4];
    const int n = ClipToDepth(corner, clip_plane, polygon);
    // Fan (0, i, i + 1); only the polygon's own edges are mesh edges.
    for (int i = 1; i + 1 < n; ++i) {
      ClipVertex first = polygon[0], last = polygon[i + 1];
      first.edge_to_next = i == 1 && polygon[0].edge_to_next;
      last.edge_to_next = i + 2 == n && polygon[n - 1].edge_to_next;
      const ClipVertex* const fan[3] = {&first, &polygon[i], &last};
      DrawTriangle(fan, view, back_face, line_half_width, buffers);
    }
  }
}

// Per-render constants of the lighting.
struct Lighting {
  glm::dvec3 eye;
  double y_low = 0, y_span = 1;  // height tint range
  // Darkening grows linearly over the visible distance range [fog_near, fog_near +
  // fog_span] up to fog_max, which is smaller when that range is shallow against its
  // distance (a wall seen face on should not get a dark vignette).
  double fog_near = 0, fog_span = 1, fog_max = kFogMax;
};

// Colour of a visible sample; `hollow` from HollowFactors, `line` the wireframe coverage.
glm::dvec3 Shade(const Lighting& l, const glm::dvec3& world, const glm::dvec3& normal,
                 bool back_face, double hollow, double line) {
  const glm::dvec3 to_eye = l.eye - world;
  const double distance = glm::length(to_eye);
  const glm::dvec3 view_dir = distance > 0 ? to_eye / distance : glm::dvec3(0.0);
  const double head = std::max(0.0, glm::dot(normal, view_dir));
  glm::dvec3 colour;
  if (back_face) {
    colour = kBackFace * (0.35 + 0.65 * head);
  } else {
    const double h = Clamp01((world.y - l.y_low) / l.y_span);
    const glm::dvec3 albedo = kRockLow + (kRockHigh - kRockLow) * h;
    // Half-wrapped key light keeps its terminator soft, like diffuse light in a cave.
    const double key = std::max(0.0, (glm::dot(normal, kKeyDirection) + kKeyWrap) / (1 + kKeyWrap));
    const glm::dvec3 ambient =
        kGroundAmbient + (kSkyAmbient - kGroundAmbient) * (0.5 + 0.5 * normal.y);
    colour = albedo * (ambient + kKeyColour * key + kHeadColour * head);
  }
  colour *= hollow;
  colour += (kLineColour - colour) * (kLineOpacity * line);
  const double t = Clamp01((distance - l.fog_near) / l.fog_span);
  return colour + (kFogColour - colour) * (l.fog_max * t);
}

// Two passes of a box blur of radius r along rows then columns (about a Gaussian),
// taking zero outside the image (callers divide by an equally blurred weight).
void Blur(int width, int height, int r, std::vector<double>* values) {
  std::vector<double> line;
  for (int pass = 0; pass < 4; ++pass) {
    const bool rows = pass % 2 == 0;
    const int n = rows ? width : height, lines = rows ? height : width;
    const size_t step = rows ? 1 : static_cast<size_t>(width);
    line.resize(static_cast<size_t>(n));
    for (int l = 0; l < lines; ++l) {
      const size_t start = rows ? static_cast<size_t>(l) * width : static_cast<size_t>(l);
      for (int i = 0; i < n; ++i) line[i] = (*values)[start + i * step];
      double sum = 0;
      for (int i = 0; i < std::min(r, n); ++i) sum += line[i];
      for (int i = 0; i < n; ++i) {
        if (i + r < n) sum += line[i + r];
        if (i - r - 1 >= 0) sum -= line[i - r - 1];
        (*values)[start + i * step] = sum / (2 * r + 1);
      }
    }
  }
}

// Per pixel, a factor in [kHollowFloor, 1] that darkens hollows and creases: unsharp
// masking of the depth buffer (Luft, Colditz and Deussen 2006), a cheap, deterministic
// stand-in for ambient occlusion. A pixel deeper than the blurred depth around it is
// in a hollow. Uncovered samples take no part, so silhouettes get no halo.
std::vector<double> HollowFactors(const SampleBuffers& b, int ss, int width, int height) {
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<double> depth(pixels, 0.0), weight(pixels, 0.0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = static_cast<size_t>(y) * width + x;
      for (int j = 0; j < ss; ++j) {
        for (int k = 0; k < ss; ++k) {
          const float d = b.depth[static_cast<size_t>(y * ss + j) * b.width + x * ss + k];
          if (std::isinf(d)) continue;
          depth[p] += d;
          weight[p] += 1;
        }
      }
    }
  }
  std::vector<double> own(pixels);
  for (size_t p = 0; p < pixels; ++p) own[p] = weight[p] > 0 ? depth[p] / weight[p] : 0.0;
  const int r = std::max(1, static_cast<int>(kHollowRadius * height));
  Blur(width, height, r, &depth);
  Blur(width, height, r, &weight);
  std::vector<double> factor(pixels, 1.0);
  for (size_t p = 0; p < pixels; ++p) {
    if (own[p] <= 0 || weight[p] <= 0) continue;
    const double around = depth[p] / weight[p];
    factor[p] =
        std::max(kHollowFloor, std::min(1.0, 1.0 + kHollowGain * (around - own[p]) / own[p]));
  }
  return factor;
}

glm::dvec3 Background(double y_fraction) {
  return kBackgroundTop + (kBackgroundBottom - kBackgroundTop) * y_fraction;
}

uint8_t Encode(double linear) {
  return static_cast<uint8_t>(std::pow(Clamp01(linear), 1.0 / 2.2) * 255.0 + 0.5);
}

glm::dvec3 Corner(const glm::dvec3& lo, const glm::dvec3& hi, int corner) {
  return {corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z};
}

void Bounds(const Mesh& mesh, glm::dvec3* lo, glm::dvec3* hi) {
  *lo = glm::dvec3(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const glm::dvec3& p : mesh.positions) {
    if (!Finite(p)) continue;
    *lo = glm::min(*lo, p);
    *hi = glm::max(*hi, p);
  }
  if (!(lo->x <= hi->x)) {
    *lo = glm::dvec3(0.0);
    *hi = glm::dvec3(1.0);
  }
}

double TanHalfFov(const Camera& camera) {
  return std::tan(camera.fov_degrees / 2.0 * std::numbers::pi / 180.0);
}

}  // namespace

Camera CutawayCamera(const Mesh& mesh) {
  glm::dvec3 lo, hi;
  Bounds(mesh, &lo, &hi);
  Camera camera;
  camera.fov_degrees = 45.0;
  camera.target = (lo + hi) / 2.0;
  // Front (+z), a little right and above: the floor and far wall both face the eye.
  const glm::dvec3 back = glm::normalize(glm::dvec3(0.40, 0.65, 1.0));
  const glm::dvec3 right = glm::normalize(glm::cross(-back, camera.up));
  const glm::dvec3 up = glm::cross(right, -back);
  // Nearest distance at which the part of the box behind the cut-away plane is inside
  // the vertical field of view (and so the horizontal one of any image at least as wide
  // as high): box corners in front of the plane are pushed back onto it, which bounds
  // the section of the box by the plane.
  const double tan_half = TanHalfFov(camera);
  double distance = 1e-6;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c = Corner(lo, hi, corner) - camera.target;
    const double off_axis = std::max(std::fabs(glm::dot(c, right)), std::fabs(glm::dot(c, up)));
    const double toward_eye = glm::dot(c, back);
    // ... and never inside the box itself (a box long along the view direction).
    distance = std::max({distance, std::min(toward_eye, 0.0) + off_axis / tan_half, toward_eye});
  }
  camera.eye = camera.target + back * (1.05 * distance);
  return camera;
}

Camera InsideCamera(const glm::dvec3& eye, const glm::dvec3& look_dir) {
  Camera camera;
  camera.fov_degrees = 75.0;
  camera.eye = eye;
  const glm::dvec3 forward = glm::normalize(look_dir);
  camera.target = eye + forward;
  camera.up = std::fabs(forward.y) > 0.99 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
  return camera;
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
  buffers.back_face.resize(samples);

  const Camera& camera = options.camera;
  const glm::dvec3 ahead = camera.target - camera.eye;
  const glm::dvec3 side = glm::cross(ahead, camera.up);
  const bool camera_ok = Finite(ahead) && Finite(side) && glm::length(ahead) > 0 &&
                         glm::length(side) > 1e-12 * glm::length(ahead) * glm::length(camera.up);
  View view;
  glm::dvec3 lo, hi;
  Bounds(mesh, &lo, &hi);
  if (camera_ok) {
    view.eye = camera.eye;
    view.forward = glm::normalize(ahead);
    view.right = glm::normalize(side);
    view.up = glm::cross(view.right, view.forward);
    view.focal = buffers.height / 2.0 / TanHalfFov(camera);
    view.centre_x = buffers.width / 2.0;
    view.centre_y = buffers.height / 2.0;
    // The near plane scales with the scene, so tiny and huge meshes both work.
    const double near_plane = 1e-4 * std::max(glm::length(hi - lo), 1e-9);
    const double clip_plane =
        options.cutaway ? std::max(near_plane, glm::length(ahead)) : near_plane;
    Rasterise(mesh, view, clip_plane, options, &buffers);
  }

  // Light the visible samples, darkening over their own distance range.
  Lighting lighting;
  lighting.eye = camera.eye;
  lighting.y_low = lo.y;
  lighting.y_span = std::max(hi.y - lo.y, 1e-9);
  double nearest = std::numeric_limits<double>::infinity(), farthest = 0;
  for (int y = 0; y < buffers.height; ++y) {
    for (int x = 0; x < buffers.width; ++x) {
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(buffers.width) + x;
      if (std::isinf(buffers.depth[i])) continue;
      const double distance =
          glm::length(view.Unproject(x + 0.5, y + 0.5, buffers.depth[i]) - camera.eye);
      nearest = std::min(nearest, distance);
      farthest = std::max(farthest, distance);
    }
  }
  lighting.fog_near = nearest;
  lighting.fog_span = std::max(farthest - nearest, 1e-9);
  lighting.fog_max = kFogMax * std::min(1.0, 3.0 * lighting.fog_span / std::max(farthest, 1e-9));

  const std::vector<double> hollow = HollowFactors(buffers, ss, options.width, options.height);
  Image image(options.width, options.height);
  for (int y = 0; y < options.height; ++y) {
    for (int x = 0; x < options.width; ++x) {
      glm::dvec3 sum(0.0);
      for (int j = 0; j < ss; ++j) {
        const int sy = y * ss + j;
        for (int k = 0; k < ss; ++k) {
          const size_t i =
              static_cast<size_t>(sy) * static_cast<size_t>(buffers.width) + x * ss + k;
          sum += std::isinf(buffers.depth[i])
                     ? Background((sy + 0.5) / buffers.height)
                     : Shade(lighting, view.Unproject(x * ss + k + 0.5, sy + 0.5, buffers.depth[i]),
                             glm::dvec3(buffers.normal[i]), buffers.back_face[i] != 0,
                             hollow[static_cast<size_t>(y) * options.width + x],
                             buffers.line[i] / 255.0);
        }
      }
      sum /= ss * ss;
      image.At(x, y) = {Encode(sum.r), Encode(sum.g), Encode(sum.b)};
    }
  }
  return image;
}

}  // namespace cave
