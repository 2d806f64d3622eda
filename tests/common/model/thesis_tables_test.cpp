// Model complexity beside thesis Tables 3.6-3.8 and 4.1: sphere foundation, Perlin
// noise, bias 0.05, depths 5-8. Our noise is not the thesis's (other permutation, other
// octave weights, unknown frequency), so the test asks for the same magnitude (within a
// factor 3) and the same growth with depth (each level's growth within -25 %/+33 % of
// the thesis's growth for that level), not the same digits. It prints both tables side by side.
#include <cstdio>

#include <gtest/gtest.h>

#include "common/model/cave_model.h"

namespace cave {
namespace {

struct Row {
  double inside, outside, vertices, triangles, samples, triangles_after;
};

// Tables 3.6, 3.7, 3.8 (approach 3) and 4.1, depths 5-8.
constexpr Row kThesis[4] = {
    {172, 250, 654, 1296, 3992, 1344},
    {606, 1012, 2093, 5196, 29642, 5388},
    {2284, 4235, 11135, 21376, 225313, 22328},
    {9501, 17858, 47756, 90760, 1799992, 95888},
};

TEST(ThesisTables, SameMagnitudeAndGrowthAsTables36To41) {
  Row ours[4];
  std::printf(
      "depth | inside (thesis) | outside (thesis) | vertices (thesis) | "
      "triangles (thesis) | patched (thesis) | samples (thesis)\n");
  for (int i = 0; i < 4; ++i) {
    ModelParams p;
    p.depth = 5 + i;
    const ModelStats s = GenerateModel(p).stats;
    ours[i] = {double(s.inside_boundary_nodes),
               double(s.outside_boundary_nodes),
               double(s.vertices),
               double(s.triangles_before_patch),
               double(s.samples),
               double(s.triangles)};
    const Row& t = kThesis[i];
    std::printf(
        "%5d | %7.0f (%6.0f) | %7.0f (%6.0f) | %8.0f (%6.0f) | %8.0f (%6.0f) | "
        "%8.0f (%6.0f) | %8.0f (%7.0f)\n",
        p.depth, ours[i].inside, t.inside, ours[i].outside, t.outside, ours[i].vertices, t.vertices,
        ours[i].triangles, t.triangles, ours[i].triangles_after, t.triangles_after, ours[i].samples,
        t.samples);
  }
  auto check = [&](double Row::*field, const char* name) {
    for (int i = 0; i < 4; ++i) {
      const double ratio = ours[i].*field / kThesis[i].*field;
      EXPECT_GT(ratio, 1.0 / 3.0) << name << " at depth " << 5 + i;
      EXPECT_LT(ratio, 3.0) << name << " at depth " << 5 + i;
      if (i > 0) {
        const double growth = ours[i].*field / ours[i - 1].*field;
        const double thesis_growth = kThesis[i].*field / kThesis[i - 1].*field;
        EXPECT_GT(growth, thesis_growth * 0.75) << name << " growth to depth " << 5 + i;
        EXPECT_LT(growth, thesis_growth * 1.33) << name << " growth to depth " << 5 + i;
      }
    }
  };
  check(&Row::inside, "inside boundary nodes");
  check(&Row::outside, "outside boundary nodes");
  check(&Row::vertices, "vertices");
  check(&Row::triangles, "triangles");
  check(&Row::triangles_after, "patched triangles");
  check(&Row::samples, "samples");
  // Sampling never exceeds approach 2 (every voxel once, Table 3.8).
  for (int i = 0; i < 4; ++i) EXPECT_LE(ours[i].samples, double(1u << (3 * (4 + i))));
}

}  // namespace
}  // namespace cave
