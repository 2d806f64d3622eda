// A small software rasteriser for pictures of cave meshes like thesis Fig. 4.9 and
// Fig. 5.10 (solid walls, optionally with the wireframe over them), seen from outside
// with the near half cut away or from a point inside the cave.
//
// Pipeline: perspective projection, clipping of every triangle against the near (or
// cut-away) plane in view space, supersampled z-buffer rasterisation, then lighting of
// the visible samples with their interpolated normals (mesh normals when present, else
// flat face normals). The light is a warm key light from above, a neutral headlight at
// the eye and a sky/ground ambient over a rock colour tinted by height (y is up, as in
// the octree). Depth cues: darkening over the visible distance range, and an unsharp
// mask of the depth buffer that darkens hollows and creases (a cheap ambient
// occlusion). Front faces (the air side) are the cave walls; back faces (the rock
// side) are culled or drawn dark red-brown.
//
// Memory: about 18 bytes per sample plus 32 per pixel (130 MB at the default 1280 x 960
// with 2 x 2 supersampling); time about 0.3 to 0.8 s for a million triangles.
//
// Deterministic: single-threaded, triangles drawn in mesh order with a strict depth
// test, so the same mesh and options always give the same pixels.
//
// Thread safety: pure functions; concurrent calls are safe.
#pragma once

#include <glm/vec3.hpp>

#include "common/mesh/mesh.h"
#include "common/render/image.h"

namespace cave {

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 1.0};
  glm::dvec3 target{0.0};        // looked at; the cut-away plane passes through it
  glm::dvec3 up{0.0, 1.0, 0.0};  // need not be orthogonal to the view direction
  double fov_degrees = 60.0;     // vertical field of view
};

// Outside the mesh's bounding box, looking at its centre from the front (+z), a little
// to the right and from above, at the distance where the part of the box left by the
// cut-away fills a 45 degree field of view. An empty mesh is treated as the unit cube
// at the origin.
Camera CutawayCamera(const Mesh& mesh);

// At `eye` looking along `look_dir` (any length > 0) with a wide 75 degree view; up is
// +y unless the view is nearly vertical, then +z. The target is one unit ahead, so use
// cutaway = false with it.
Camera InsideCamera(const glm::dvec3& eye, const glm::dvec3& look_dir);

struct RenderOptions {
  int width = 1280, height = 960;  // pixels, 1..16384 each
  Camera camera;
  // Dark lines on every mesh edge, over the shaded surface (distance to the edge in
  // screen space, so hidden edges stay hidden).
  bool wireframe = false;
  // Cut away everything nearer than the plane through camera.target facing the camera
  // (triangles crossing it are clipped), so the interior is visible from outside.
  bool cutaway = true;
  // true: back faces are not drawn; false: they are drawn in a dark rock colour.
  bool cull_back_faces = true;
  // Samples per pixel along each axis (1..4); 2 gives smooth edges and lines.
  int supersampling = 2;
};

// Renders `mesh` (which it does not keep). Triangles with out-of-range indices,
// non-finite or coincident positions, or zero projected area are skipped; an empty
// mesh, or a camera whose eye equals its target or whose up is parallel to the view
// direction, gives just the background gradient. Preconditions (asserted): sizes and
// supersampling in the ranges above, 0 < fov_degrees < 180.
Image RenderMesh(const Mesh& mesh, const RenderOptions& options);

}  // namespace cave
