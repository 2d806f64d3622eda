// A small software rasteriser for pictures of cave meshes like thesis Fig. 4.9 and
// Fig. 5.10 (solid walls, optionally with the wireframe over them), seen from outside
// with the near half cut away or from a point inside the cave.
//
// Pipeline: perspective projection, clipping of every triangle against the near plane
// (and the cut-away plane), supersampled z-buffer rasterisation of both faces, the rock
// block of the cut-away view, ink outlines, then lighting of the visible samples with
// their interpolated normals (mesh normals when present, else flat face normals).
//
// Front faces (the air side) are the cave walls, in a warm limestone colour tinted by
// height (y is up, as in the octree) with a fine noise grain. Everything on the stone
// side is rock, in a dark cool grey with faint bedding layers: back faces, and in the
// cut-away view the block of stone around the cave, whose flat section where the cut
// passes through the rock frames the opening into the cave.
//
// Light: a torch near the eye whose strength falls off with distance, a directional
// key light from above, and a sky/ground ambient darkened by screen-space ambient
// occlusion from the depth buffer. Cut-away view: the key light shines in through the
// cut, a little above the eye's direction, and casts soft shadows from a shadow map, so
// the upper walls behind the rim lie in shade; walls darken with their depth behind
// the cut, so the hollow reads as a hollow. Inside view: mostly the torch (inside a
// closed cave a shadowed key light would leave everything dark, so it is a weak
// unshadowed fill), darkening with distance. A soft highlight roll-off then gamma
// encoding finish both.
//
// Memory: about 18 bytes per sample plus 30 per pixel and a 16 MB shadow map (about
// 130 MB at the default 1280 x 960 with 2 x 2 supersampling). Time for 100k triangles
// at that size: about 0.5 s cut away, 0.7 s inside (one core).
//
// Deterministic: single-threaded, triangles drawn in mesh order with a strict depth
// test, no random numbers (sample patterns are fixed), so the same mesh and options
// always give the same pixels.
//
// Thread safety: pure functions; concurrent calls are safe.
#pragma once

#include <glm/vec3.hpp>

#include "client/render/image.h"
#include "common/mesh/mesh.h"

namespace cave {

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 1.0};
  glm::dvec3 target{0.0};        // looked at
  glm::dvec3 up{0.0, 1.0, 0.0};  // need not be orthogonal to the view direction
  double fov_degrees = 60.0;     // vertical field of view
};

// Outside the mesh, in front (+z), 40 degrees to the right and 35 degrees above,
// looking down at the cut-away view of RenderOptions::cutaway: the cut is the plane z =
// centre of the mesh's bounding box, seen at an angle, with the block's top and right
// side in view too. Framed so the rock block left by the cut fills a 45 degree field of
// view. An empty mesh is treated as the unit cube at the origin.
Camera CutawayCamera(const Mesh& mesh);

// The same viewpoint framing the mesh's bounding box itself, for a view of everything
// with cutaway = false (the caves seen from outside, through the rock).
Camera OverviewCamera(const Mesh& mesh);

// At `eye` looking along `look_dir` (any length > 0) with a wide 85 degree view; up is
// +y unless the view is nearly vertical, then +z. The target is one unit ahead; use it
// with cutaway = false.
Camera InsideCamera(const glm::dvec3& eye, const glm::dvec3& look_dir);

// A view from inside the cave around `core` (a point in its air, such as the seed of
// the air flood fill) that shows the walls and floor receding: standing 85% of the way
// from the core to the wall behind it (toward -x and a little -z), at an eye height of
// 12% of the floor-to-ceiling height there, looking back past the core and to the
// side. The walls are found by casting rays against the mesh (time linear in its
// triangles, a few ms for 100k); the eye stays on segments that are in the cave's air.
// If no wall is hit behind the core (an empty or open mesh), InsideCamera at the core
// looking the same way. Use it with cutaway = false.
Camera CaveInteriorCamera(const Mesh& mesh, const glm::dvec3& core);

struct RenderOptions {
  int width = 1280, height = 960;  // pixels, 1..16384 each
  Camera camera;
  // Dark lines on every mesh edge, over the shaded surface (distance to the edge in
  // screen space, so hidden edges stay hidden).
  bool wireframe = false;
  // true: the view from outside. The cut is the plane through the centre of the
  // bounding box of the mesh's triangles, perpendicular to the coordinate axis closest
  // to the view direction; everything on the eye's side of it is removed (triangles
  // crossing it are clipped). The stone is shown as a block: that bounding box grown by
  // 5% of its largest side on every side, minus the removed half. Where the cut passes
  // through the cave's air, the walls behind are seen through the opening; everywhere
  // else the block's faces are drawn as rock, so the cut reads as a flat section of
  // stone around the opening. (This relies on the mesh being closed: the first surface
  // behind a point of the cut in the rock shows its back.) If the eye is inside the
  // block, no block is drawn.
  // false: the inside view, nothing removed, lit mostly by the torch near the eye.
  bool cutaway = true;
  // Samples per pixel along each axis (1..4); 2 gives smooth edges and lines.
  int supersampling = 2;
};

// Options for a picture of a region of the chunked world (cave-client generate and
// fetch): the region's mesh is open where the region cuts the caves, so a cut-away
// block would hide most of it; the view is from inside instead, CaveInteriorCamera
// around `inside` (the region's centre or focus, normally in a chamber's air).
RenderOptions RegionViewOptions(const Mesh& mesh, const glm::dvec3& inside);

// Renders `mesh` (which it does not keep). Triangles with out-of-range indices,
// non-finite or coincident positions, or zero projected area are skipped; an empty
// mesh, or a camera whose eye equals its target or whose up is parallel to the view
// direction, gives just the background gradient. Preconditions (asserted): sizes and
// supersampling in the ranges above, 0 < fov_degrees < 180.
Image RenderMesh(const Mesh& mesh, const RenderOptions& options);

}  // namespace cave
