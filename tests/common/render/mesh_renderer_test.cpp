#include "common/render/mesh_renderer.h"

#include <cmath>
#include <utility>

#include <gtest/gtest.h>

namespace cave {
namespace {

// Cube [lo, hi]^3, two triangles a face; fronts outward (a solid) or inward (a room of
// air, as the cave pipeline orients its walls).
Mesh Cube(double lo, double hi, bool fronts_inward) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
  // Outward counter-clockwise quads, indices x + 2y + 4z.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    Triangle a{uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2])};
    Triangle b{uint32_t(q[0]), uint32_t(q[2]), uint32_t(q[3])};
    if (fronts_inward) {
      std::swap(a[1], a[2]);
      std::swap(b[1], b[2]);
    }
    m.triangles.push_back(a);
    m.triangles.push_back(b);
  }
  return m;
}

RenderOptions Small(const Camera& camera) {
  RenderOptions o;
  o.width = 96;
  o.height = 72;
  o.camera = camera;
  return o;
}

// Pixels that differ from the background-only render with the same options.
int CoveredPixels(const Image& image, const RenderOptions& o) {
  const Image background = RenderMesh(Mesh{}, o);
  int covered = 0;
  for (size_t i = 0; i < image.pixels.size(); ++i)
    covered += image.pixels[i] != background.pixels[i];
  return covered;
}

TEST(MeshRendererTest, SolidCubeCoversTheCentre) {
  const Mesh cube = Cube(0, 1, /*fronts_inward=*/false);
  RenderOptions o = Small(CutawayCamera(cube));
  o.cutaway = false;
  const Image image = RenderMesh(cube, o);
  ASSERT_EQ(image.width, 96);
  ASSERT_EQ(image.height, 72);
  const Image background = RenderMesh(Mesh{}, o);
  EXPECT_NE(image.At(48, 36), background.At(48, 36));
  const int covered = CoveredPixels(image, o);
  EXPECT_GT(covered, 96 * 72 / 10);
  EXPECT_LT(covered, 96 * 72);  // the corners stay background
}

TEST(MeshRendererTest, CutawayOpensARoomAndRemovesASolid) {
  // A room seen from outside: the near walls are cut away and the far walls face us.
  const Mesh room = Cube(0, 1, /*fronts_inward=*/true);
  const RenderOptions o = Small(CutawayCamera(room));
  ASSERT_TRUE(o.cutaway);
  EXPECT_GT(CoveredPixels(RenderMesh(room, o), o), 96 * 72 / 10);
  // A solid cube seen along an axis and cut at its centre: the face toward the eye is
  // cut away and every face behind the plane shows its back (rock) side: culled.
  Camera axial;
  axial.eye = {0.5, 0.5, 5.0};
  axial.target = glm::dvec3(0.5);
  const RenderOptions along_z = Small(axial);
  const Mesh solid = Cube(0, 1, false);
  EXPECT_EQ(CoveredPixels(RenderMesh(solid, along_z), along_z), 0);
  RenderOptions uncut = along_z;
  uncut.cutaway = false;
  EXPECT_GT(CoveredPixels(RenderMesh(solid, uncut), uncut), 150);
}

TEST(MeshRendererTest, InsideViewClipsAtTheNearPlane) {
  // From the centre of a room every ray hits a wall, so any triangle dropped (rather
  // than clipped) where it crosses the near plane would leave background showing.
  const Mesh room = Cube(-1, 1, /*fronts_inward=*/true);
  for (const glm::dvec3& look :
       {glm::dvec3(0, 0, -1), glm::dvec3(1, 0.3, 0.2), glm::dvec3(0, -1, 0)}) {
    RenderOptions o = Small(InsideCamera(glm::dvec3(0.1, 0.2, -0.3), look));
    o.cutaway = false;
    EXPECT_EQ(CoveredPixels(RenderMesh(room, o), o), 96 * 72) << look.x << " " << look.y;
  }
}

TEST(MeshRendererTest, BackFacesAreCulledOrDrawnDark) {
  // Inside a solid cube every wall shows its back (rock) side.
  const Mesh solid = Cube(-1, 1, /*fronts_inward=*/false);
  RenderOptions o = Small(InsideCamera(glm::dvec3(0.0), glm::dvec3(0, 0, -1)));
  o.cutaway = false;
  EXPECT_EQ(CoveredPixels(RenderMesh(solid, o), o), 0);
  o.cull_back_faces = false;
  const Image image = RenderMesh(solid, o);
  EXPECT_EQ(CoveredPixels(image, o), 96 * 72);
  const Rgb8 centre = image.At(48, 36);
  EXPECT_GT(centre.r, centre.g);  // dark red-brown
  EXPECT_LT(centre.r, 128);
}

TEST(MeshRendererTest, WireframeDrawsDarkEdges) {
  const Mesh room = Cube(0, 1, /*fronts_inward=*/true);
  RenderOptions o = Small(CutawayCamera(room));
  const Image solid = RenderMesh(room, o);
  o.wireframe = true;
  const Image wire = RenderMesh(room, o);
  int darker = 0, lighter = 0;
  for (size_t i = 0; i < wire.pixels.size(); ++i) {
    darker += wire.pixels[i].g < solid.pixels[i].g;
    lighter += wire.pixels[i].g > solid.pixels[i].g;
  }
  EXPECT_GT(darker, 50);
  EXPECT_EQ(lighter, 0);
}

TEST(MeshRendererTest, EmptyAndDegenerateMeshesGiveTheBackground) {
  RenderOptions o = Small(Camera{});
  const Image background = RenderMesh(Mesh{}, o);
  EXPECT_NE(background.At(0, 0), background.At(0, 71));  // a vertical gradient
  Mesh bad;
  bad.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {0, 0, std::nan("")}};
  bad.triangles = {{0, 1, 2}, {0, 0, 1}, {0, 1, 7}, {0, 1, 3}};  // line, repeat, range, NaN
  EXPECT_EQ(RenderMesh(bad, o), background);
  // A camera with no direction draws nothing either.
  o.camera.target = o.camera.eye;
  EXPECT_EQ(RenderMesh(Cube(0, 1, false), o), background);
}

TEST(MeshRendererTest, RenderingIsDeterministic) {
  Mesh room = Cube(0, 1, /*fronts_inward=*/true);
  RenderOptions o = Small(CutawayCamera(room));
  o.wireframe = true;
  EXPECT_EQ(RenderMesh(room, o), RenderMesh(room, o));
  // Per-vertex normals change the shading but stay deterministic too.
  room.normals.assign(room.positions.size(), glm::dvec3(0, 1, 0));
  const Image smooth = RenderMesh(room, o);
  EXPECT_EQ(smooth, RenderMesh(room, o));
  EXPECT_NE(smooth, RenderMesh(Cube(0, 1, true), o));
}

TEST(MeshRendererTest, CutawayCameraIsOutsideAboveAndLooksAtTheCentre) {
  const Mesh cube = Cube(10, 20, false);
  const Camera c = CutawayCamera(cube);
  EXPECT_EQ(c.target, glm::dvec3(15.0));
  EXPECT_GT(c.eye.y, 20.0);
  EXPECT_GT(c.eye.z, 20.0);
  const Camera inside = InsideCamera(glm::dvec3(1, 2, 3), glm::dvec3(0, -5, 0));
  EXPECT_EQ(inside.eye, glm::dvec3(1, 2, 3));
  EXPECT_EQ(inside.target, glm::dvec3(1, 1, 3));
  EXPECT_EQ(inside.up, glm::dvec3(0, 0, 1));  // straight down: +y cannot be up
}

}  // namespace
}  // namespace cave
