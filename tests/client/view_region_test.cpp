// MakeViewRegion (client/view_region.h): a sphere around the position, focus at the
// centre, always inside the world's bounds grown by one chunk (the server's rule), and
// its chunk set is common/chunk/region.h's.
#include "client/view_region.h"

#include <gtest/gtest.h>

#include "common/chunk/region.h"

namespace cave {
namespace {

protocol::WorldInfo World() {
  protocol::WorldInfo w;
  w.voxel_size = 0.5;
  w.chunk_size = 32;  // 16 m chunks
  w.bounds_min = {-100, -50, -100};
  w.bounds_max = {100, 50, 100};
  return w;
}

// The server's check (server/request_handler.cpp CheckRegion), restated.
bool InsideGrownBounds(const protocol::RegionRequest& r, const protocol::WorldInfo& w) {
  const double m = w.voxel_size * w.chunk_size;
  for (int a = 0; a < 3; ++a) {
    if (r.centre[a] - r.radius < w.bounds_min[a] - m) return false;
    if (r.centre[a] + r.radius > w.bounds_max[a] + m) return false;
  }
  return true;
}

TEST(ViewRegionTest, ASphereOfTheRadiusInTheMiddleOfTheWorld) {
  const protocol::WorldInfo w = World();
  const ViewRegion v = MakeViewRegion(w, {1, 2, 3}, 24, 7);
  EXPECT_EQ(v.request.request_id, 7u);
  EXPECT_EQ(v.request.kind, protocol::RegionRequest::Kind::kSphere);
  EXPECT_EQ(v.request.centre, glm::dvec3(1, 2, 3));
  EXPECT_EQ(v.request.radius, 24);
  ASSERT_TRUE(v.request.focus);
  EXPECT_EQ(*v.request.focus, v.request.centre);
  EXPECT_TRUE(v.request.held.empty());
  EXPECT_EQ(v.keys, ChunksOfSphere({1, 2, 3}, 24, 0.5, 32));
  EXPECT_FALSE(v.keys.empty());
}

TEST(ViewRegionTest, NearAndBeyondTheEdgeItIsClippedToTheGrownBounds) {
  const protocol::WorldInfo w = World();
  for (const glm::dvec3& p : {glm::dvec3(99, 0, 0), glm::dvec3(0, -49.9, 0),
                              glm::dvec3(100, 50, 100), glm::dvec3(1e6, -1e6, 0)}) {
    const ViewRegion v = MakeViewRegion(w, p, 40, 1);
    EXPECT_TRUE(InsideGrownBounds(v.request, w)) << p.x << " " << p.y << " " << p.z;
    EXPECT_GT(v.request.radius, 15.9);  // at least a chunk's width less the slack
    EXPECT_LE(v.request.radius, 40);
    EXPECT_FALSE(v.keys.empty());
  }
  // The unclipped sphere at the corner would break the rule: the check can fail.
  protocol::RegionRequest unclipped;
  unclipped.centre = {100, 50, 100};
  unclipped.radius = 40;
  EXPECT_FALSE(InsideGrownBounds(unclipped, w));
}

}  // namespace
}  // namespace cave
