#include "client/render/mesh_renderer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

#include "client/render/ambient_occlusion.h"
#include "client/render/cutaway_block.h"
#include "client/render/rasteriser.h"
#include "client/render/scene.h"
#include "client/render/shading.h"
#include "client/render/shadow_map.h"
#include "common/noise/perlin_noise.h"

// RenderMesh runs the stages of mesh_renderer.h's pipeline in order, each in its own
// file: scene.h (view, bounds), cutaway_block.h (the cut and the rock block),
// shadow_map.h, rasteriser.h (clipping, z-buffer, outlines), ambient_occlusion.h
// (per-pixel occlusion, shadow and grain terms) and shading.h (light, colour, encoding).

namespace cave {
namespace {

using namespace render;

// What the stages of one render share. Not copyable: lighting.cut points at cut.
struct Scene {
  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  glm::dvec3 size{0.0};  // of the bounding box of the drawable triangles
  double scale = 0;      // its largest side
  Look look{};
  View view;
  Cut cut;
  std::vector<HalfSpace> planes;  // world-space clipping: the near plane, the cut
  Lighting lighting;
  ShadowMap shadow_map;  // cut-away view only
  bool drawn = false;    // the camera is usable and the mesh has drawable triangles
};

// Bounds, look, view, clipping planes and the lights that do not depend on what is
// visible; in the cut-away view also the key light through the cut and its shadow map.
void SetUpScene(const Mesh& mesh, const RenderOptions& options, const SampleBuffers& buffers,
                Scene* scene) {
  const Camera& camera = options.camera;
  const glm::dvec3 ahead = camera.target - camera.eye;
  glm::dvec3 lo, hi;
  const bool drawable = Bounds(mesh, &lo, &hi);
  scene->size = hi - lo;
  scene->scale = std::max({scene->size.x, scene->size.y, scene->size.z});
  scene->look = options.cutaway ? kCutawayLook : kInsideLook;
  Lighting& lighting = scene->lighting;
  lighting.look = scene->look;
  lighting.eye = camera.eye;
  lighting.sun = kInsideSun;
  lighting.y_low = lo.y;
  lighting.y_span = std::max(scene->size.y, 1e-9);
  scene->cut = MakeCut(lo, hi, -ahead);
  scene->drawn = CameraUsable(camera) && drawable;
  if (!scene->drawn) return;
  const View& view = scene->view = MakeView(camera, buffers.width, buffers.height);
  // The near plane scales with the scene, so tiny and huge meshes both work.
  scene->planes = {
      {view.forward, glm::dot(view.forward, view.eye) + 1e-4 * glm::length(scene->size)}};
  if (options.cutaway) {
    const Cut& cut = scene->cut;
    const std::vector<HalfSpace> keep = {{-cut.normal, -cut.offset}};  // the far side
    scene->planes.push_back(keep[0]);
    // The key light comes from above, from the eye's side of the cut and a little from
    // the right, so it falls in through the cut at an angle and the rim casts shadows.
    lighting.sun = glm::normalize(-view.forward + glm::dvec3(0, 0.4, 0) + 0.1 * view.right);
    lighting.cut = &cut;
    scene->shadow_map =
        MakeShadowMap(mesh, lighting.sun, keep, cut.block_lo, cut.block_hi,
                      std::min(kMaxShadowSize, std::max(buffers.width, buffers.height)));
  }
}

// Rasterises the mesh, then the rock block of the cut-away view (unless the eye is
// inside it), then the outlines.
void DrawScene(const Mesh& mesh, const RenderOptions& options, const Scene& scene,
               SampleBuffers* buffers) {
  if (!scene.drawn) return;
  Rasterise(mesh, scene.view, scene.planes, options, buffers);
  if (options.cutaway && !InsideBox(options.camera.eye, scene.cut.block_lo, scene.cut.block_hi)) {
    AddBlock(scene.cut, scene.view, buffers);
  }
  AddOutlines(buffers);
}

// Scales the torch and the darkening to the distances of the visible samples.
void FitLightsToView(const SampleBuffers& buffers, Scene* scene) {
  const View& view = scene->view;
  Lighting& lighting = scene->lighting;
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
  lighting.torch_reach = scene->look.torch_reach * mean_distance;
  lighting.torch =
      view.eye + (view.right * kTorchOffset.x + view.up * kTorchOffset.y) * mean_distance;
  if (lighting.cut) {
    lighting.fog_span = std::max(scene->size[scene->cut.axis] / 2.0, 1e-9);
    lighting.fog_max = scene->look.fog_max;
  } else {
    lighting.fog_near = nearest;
    lighting.fog_span = std::max(farthest - nearest, 1e-9);
    lighting.fog_max =
        scene->look.fog_max * std::min(1.0, 3.0 * lighting.fog_span / std::max(farthest, 1e-9));
  }
}

// Linear colour of pixel (x, y), `pixel` its index, from its ss x ss samples.
glm::dvec3 PixelColour(const SampleBuffers& buffers, const Scene& scene, const PixelTerms& terms,
                       int ss, int x, int y, size_t pixel) {
  const View& view = scene.view;
  const Lighting& lighting = scene.lighting;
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
      uniform = !std::isinf(d) && buffers.line[i] == 0 && buffers.stone[i] == buffers.stone[first];
      depth_sum += d;
      depth_min = std::min(depth_min, d);
      depth_max = std::max(depth_max, d);
      normal_sum += glm::dvec3(buffers.normal[i]);
    }
  }
  if (uniform && depth_max <= 1.01 * depth_min && glm::length(normal_sum) > 0) {
    const glm::dvec3 ray = view.Ray((x + 0.5) * ss, (y + 0.5) * ss);
    return Shade(lighting, view.eye + ray * (depth_sum / (ss * ss)), glm::normalize(normal_sum),
                 buffers.stone[first] != 0, terms.open[pixel], terms.lit[pixel],
                 buffers.stone[first] == terms.stone[pixel] ? terms.grain[pixel] : 1.0, 0.0);
  }
  glm::dvec3 colour(0.0);
  for (int j = 0; j < ss; ++j) {
    const int sy = y * ss + j;
    for (int k = 0; k < ss; ++k) {
      const int sx = x * ss + k;
      const size_t i = buffers.Index(sx, sy);
      if (std::isinf(buffers.depth[i])) {
        colour += Background((sy + 0.5) / buffers.height);
        continue;
      }
      colour +=
          Shade(lighting, view.eye + view.Ray(sx + 0.5, sy + 0.5) * double(buffers.depth[i]),
                glm::dvec3(buffers.normal[i]), buffers.stone[i] != 0, terms.open[pixel],
                terms.lit[pixel], buffers.stone[i] == terms.stone[pixel] ? terms.grain[pixel] : 1.0,
                buffers.line[i] / 255.0);
    }
  }
  return colour / double(ss * ss);
}

}  // namespace

Image RenderMesh(const Mesh& mesh, const RenderOptions& options) {
  assert(options.width >= 1 && options.width <= 16384);
  assert(options.height >= 1 && options.height <= 16384);
  assert(options.supersampling >= 1 && options.supersampling <= 4);
  assert(options.camera.fov_degrees > 0 && options.camera.fov_degrees < 180);
  const int ss = options.supersampling;
  SampleBuffers buffers = MakeSampleBuffers(options.width * ss, options.height * ss);
  Scene scene;
  SetUpScene(mesh, options, buffers, &scene);
  DrawScene(mesh, options, scene, &buffers);
  FitLightsToView(buffers, &scene);

  const PerlinNoise noise(1);
  TermParams params;
  params.ao_radius = kAoRadius * scene.scale;
  params.shadows = scene.lighting.cut ? &scene.shadow_map : nullptr;
  params.softness = kShadowSoftness * scene.scale;
  params.noise = &noise;
  params.grain_frequency = 1.0 / (kGrainSize * scene.scale);
  const PixelTerms terms =
      ComputePixelTerms(buffers, scene.view, ss, options.width, options.height, params);

  Image image(options.width, options.height);
  const double exposure = scene.look.exposure;
  for (int y = 0; y < options.height; ++y) {
    for (int x = 0; x < options.width; ++x) {
      const size_t pixel = static_cast<size_t>(y) * options.width + x;
      const glm::dvec3 colour = PixelColour(buffers, scene, terms, ss, x, y, pixel);
      image.At(x, y) = {Encode(colour.r, exposure), Encode(colour.g, exposure),
                        Encode(colour.b, exposure)};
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
