#include "client/render/mesh_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace cave {
namespace {

// Box [lo, hi], two triangles a face; fronts outward (a solid) or inward (a room of
// air, as the cave pipeline orients its walls).
Mesh Box(const glm::dvec3& lo, const glm::dvec3& hi, bool fronts_inward) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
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

Mesh Cube(double lo, double hi, bool fronts_inward) {
  return Box(glm::dvec3(lo), glm::dvec3(hi), fronts_inward);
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

// The pixel that world point p projects to, by the renderer's camera conventions.
Rgb8 PixelOf(const Image& image, const Camera& c, const glm::dvec3& p) {
  const glm::dvec3 forward = glm::normalize(c.target - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double focal =
      image.height / 2.0 / std::tan(c.fov_degrees / 2.0 * std::numbers::pi / 180.0);
  const glm::dvec3 rel = p - c.eye;
  const double z = glm::dot(rel, forward);
  const int x = static_cast<int>(image.width / 2.0 + glm::dot(rel, right) / z * focal);
  const int y = static_cast<int>(image.height / 2.0 - glm::dot(rel, up) / z * focal);
  EXPECT_TRUE(x >= 0 && y >= 0 && x < image.width && y < image.height) << x << " " << y;
  return image.At(std::clamp(x, 0, image.width - 1), std::clamp(y, 0, image.height - 1));
}

int Brightness(const Rgb8& c) {
  return c.r + c.g + c.b;
}
// Limestone walls are warm (red well above blue); the rock is a cool grey.
bool Warm(const Rgb8& c) {
  return c.r > c.b + 20;
}
bool Grey(const Rgb8& c) {
  return std::abs(c.r - c.b) <= 12 && c.r < 160;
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

TEST(MeshRendererTest, CutawayShowsTheRoomThroughASectionOfRock) {
  // The cut is the plane z = 0.5 through the room [0, 1]^3; the block of rock around it
  // reaches 0.05 beyond the room on every side.
  const Mesh room = Cube(0, 1, /*fronts_inward=*/true);
  RenderOptions o = Small(CutawayCamera(room));
  o.width = 192;
  o.height = 144;
  ASSERT_TRUE(o.cutaway);
  const Image image = RenderMesh(room, o);
  const Image background = RenderMesh(Mesh{}, o);
  const auto rock = [&](const Image& picture, const glm::dvec3& p) {
    const Rgb8 c = PixelOf(picture, o.camera, p);
    return Grey(c) && c != PixelOf(background, o.camera, p);
  };
  // Through the cut where it is air: the room's far walls, in limestone.
  const Rgb8 opening = PixelOf(image, o.camera, {0.5, 0.5, 0.5});
  EXPECT_TRUE(Warm(opening)) << int(opening.r) << " " << int(opening.b);
  // The cut where it is rock, between the room and the block's edge: the section.
  EXPECT_TRUE(rock(image, {1.025, 0.5, 0.5}));
  EXPECT_LT(Brightness(PixelOf(image, o.camera, {1.025, 0.5, 0.5})), Brightness(opening));
  // So is the cut below the room, where no wall lies behind it (the eye looks down),
  // and the block's top face; beyond the block there is only background.
  EXPECT_TRUE(rock(image, {0.5, -0.025, 0.5}));
  EXPECT_TRUE(rock(image, {0.5, 1.05, 0.2}));
  EXPECT_EQ(image.At(0, 0), background.At(0, 0));

  // The same box with its faces turned outward is a solid: the cut through it is all
  // rock, and the opening shows no wall.
  const Image solid = RenderMesh(Cube(0, 1, /*fronts_inward=*/false), o);
  EXPECT_TRUE(rock(solid, {0.5, 0.5, 0.5}));
}

TEST(MeshRendererTest, CutawayDarkensDeeperIntoTheHole) {
  // A room long along z, cut at z = 0: the floor just behind the cut against the floor
  // at the far end, three units deeper.
  const Mesh room = Box({0, 0, -3}, {1, 1, 3}, /*fronts_inward=*/true);
  RenderOptions o = Small(CutawayCamera(room));
  o.width = 192;
  o.height = 144;
  const Image image = RenderMesh(room, o);
  const Rgb8 near = PixelOf(image, o.camera, {0.5, 0.0, -0.2});
  const Rgb8 deep = PixelOf(image, o.camera, {0.5, 0.0, -2.8});
  EXPECT_TRUE(Warm(near));
  EXPECT_GT(Brightness(near), Brightness(deep) + 60);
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

TEST(MeshRendererTest, BackFacesAreDrawnAsDarkRock) {
  // Inside a solid cube every wall shows its back (stone) side; inside a room, the same
  // walls show their fronts, in limestone.
  RenderOptions o = Small(InsideCamera(glm::dvec3(0.0), glm::dvec3(0, 0, -1)));
  o.cutaway = false;
  const Image solid = RenderMesh(Cube(-1, 1, /*fronts_inward=*/false), o);
  const Image room = RenderMesh(Cube(-1, 1, /*fronts_inward=*/true), o);
  EXPECT_EQ(CoveredPixels(solid, o), 96 * 72);
  // Under the same warm torch light the rock is much darker and less yellow.
  const Rgb8 rock = solid.At(48, 36), wall = room.At(48, 36);
  EXPECT_TRUE(Warm(wall)) << int(wall.r) << " " << int(wall.b);
  EXPECT_LT(Brightness(rock) * 3, Brightness(wall) * 2);
  EXPECT_LT(rock.r - rock.b, wall.r - wall.b);
}

TEST(MeshRendererTest, WireframeDrawsDarkEdges) {
  const Mesh room = Cube(0, 1, /*fronts_inward=*/true);
  RenderOptions o = Small(CutawayCamera(room));
  const Image solid = RenderMesh(room, o);
  o.wireframe = true;
  const Image wire = RenderMesh(room, o);
  int darker = 0, lighter = 0;
  for (size_t i = 0; i < wire.pixels.size(); ++i) {
    darker += wire.pixels[i].g + 10 < solid.pixels[i].g;
    lighter += wire.pixels[i].g > solid.pixels[i].g + 2;  // beyond rounding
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
  EXPECT_EQ(RenderMesh(bad, o), background);                     // and no rock block around nothing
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
  // The inside view as well.
  RenderOptions inside = Small(CaveInteriorCamera(room, glm::dvec3(0.5)));
  inside.cutaway = false;
  EXPECT_EQ(RenderMesh(room, inside), RenderMesh(room, inside));
}

TEST(MeshRendererTest, CutawayCameraIsInFrontAboveAndRight) {
  const Mesh cube = Cube(10, 20, false);
  const Camera c = CutawayCamera(cube);
  // It looks at the part of the box the cut leaves (z <= 15), from outside the block.
  EXPECT_GT(c.target.x, 10.0);
  EXPECT_LT(c.target.x, 20.0);
  EXPECT_LT(c.target.z, 15.0);
  EXPECT_GT(c.eye.x, 20.0);
  EXPECT_GT(c.eye.y, 20.0);
  EXPECT_GT(c.eye.z, 20.0);
  // Elevated 30 to 40 degrees, and z the axis nearest the view, so the cut is z = 15.
  const glm::dvec3 back = glm::normalize(c.eye - c.target);
  EXPECT_NEAR(std::asin(back.y) * 180 / std::numbers::pi, 35.0, 5.0);
  EXPECT_GT(back.z, back.x);
  EXPECT_GT(back.z, back.y);
  const Camera inside = InsideCamera(glm::dvec3(1, 2, 3), glm::dvec3(0, -5, 0));
  EXPECT_EQ(inside.eye, glm::dvec3(1, 2, 3));
  EXPECT_EQ(inside.target, glm::dvec3(1, 1, 3));
  EXPECT_EQ(inside.up, glm::dvec3(0, 0, 1));  // straight down: +y cannot be up
}

TEST(MeshRendererTest, CaveInteriorCameraStandsLowInTheAirLookingAcross) {
  const Mesh room = Cube(0, 10, /*fronts_inward=*/true);
  const Camera c = CaveInteriorCamera(room, glm::dvec3(5.0));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(c.eye[i], 0.0);
    EXPECT_LT(c.eye[i], 10.0);
  }
  EXPECT_LT(c.eye.x, 3.0);         // near the wall behind
  EXPECT_LT(c.eye.y, 3.0);         // near the floor
  EXPECT_GT(c.target.x, c.eye.x);  // looking back across the core
  RenderOptions o = Small(c);
  o.cutaway = false;
  EXPECT_EQ(CoveredPixels(RenderMesh(room, o), o), 96 * 72);
  // Without walls to find it stays at the core.
  EXPECT_EQ(CaveInteriorCamera(Mesh{}, glm::dvec3(5.0)).eye, glm::dvec3(5.0));
}

}  // namespace
}  // namespace cave
