#include "client/render/rasteriser.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cave::render {
namespace {

constexpr double kLineHalfWidth = 0.55;  // pixels
constexpr uint8_t kOutline = 150;        // line coverage of outlines, of 255
constexpr float kOutlineJump = 0.03f;    // relative depth jump that makes a silhouette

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

}  // namespace

SampleBuffers MakeSampleBuffers(int width, int height) {
  SampleBuffers buffers;
  buffers.width = width;
  buffers.height = height;
  const size_t samples = static_cast<size_t>(width) * static_cast<size_t>(height);
  buffers.depth.assign(samples, std::numeric_limits<float>::infinity());
  buffers.normal.resize(samples);
  buffers.line.resize(samples);
  buffers.stone.resize(samples);
  return buffers;
}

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

}  // namespace cave::render
