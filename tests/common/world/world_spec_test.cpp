#include "common/world/world_spec.h"

#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "common/noise/prng.h"
#include "tests/common/world/default_world_spec.h"
#include "tests/common/world/world_test_util.h"

namespace cave {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

WorldSpec OneSphere() {
  WorldSpec spec;
  spec.primitives.push_back({Sphere{glm::dvec3(0.0), 10.0}, 0.5, true, 1});
  return spec;
}

// The message for `spec` after `edit`, or "" if it passes.
template <typename Edit>
std::string Problem(Edit edit, WorldSpec spec = OneSphere()) {
  edit(spec);
  const Status problem = CheckWorldSpec(spec);
  return problem ? "" : problem.error();
}

TEST(WorldSpecTest, GoodSpecsPass) {
  EXPECT_TRUE(CheckWorldSpec(OneSphere()).has_value());
  EXPECT_TRUE(CheckWorldSpec(testing::DefaultWorldSpec()).has_value());
  WorldSpec all_kinds = OneSphere();
  all_kinds.primitives.push_back(
      {Ellipsoid{glm::dvec3(5.0), glm::dvec3(1.0, 2.0, 3.0)}, 0.0, false, 2});
  all_kinds.primitives.push_back({Box{glm::dvec3(-5.0), glm::dvec3(4.0)}, 0.2, true, 3});
  all_kinds.primitives.push_back(
      {Cylinder{glm::dvec3(0.0), glm::dvec3(0.6, 0.0, 0.8), 10.0, 2.0}, 0.3, false, 4});
  all_kinds.primitives.push_back({Capsule{glm::dvec3(0.0), glm::dvec3(0.0), 1.0}, 0.0, false, 5});
  all_kinds.spawn = glm::dvec3(1.0, 2.0, 3.0);
  EXPECT_TRUE(CheckWorldSpec(all_kinds).has_value());
}

TEST(WorldSpecTest, RejectsBadNumbers) {
  EXPECT_NE(Problem([](WorldSpec& s) { s.voxel_size = kNaN; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.voxel_size = -0.5; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.voxel_size = kInf; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.chunk_size = 48; }).find("power of two"),
            std::string::npos);
  EXPECT_NE(Problem([](WorldSpec& s) { s.chunk_size = 4; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.chunk_size = 256; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.chunk_size = -32; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.noise.frequency = 0.0; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.noise.frequency = kNaN; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.noise.octaves = 17; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.noise.kind = static_cast<NoiseKind>(9); }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.bias = 0.0; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.bias = 1.0; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.bias = kNaN; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.cleanup_extent = -1; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.cleanup_extent = 65; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.smooth_iterations = 17; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.lambda = 1.5; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.lambda = kNaN; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.name = ""; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.name = "tab\there"; }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.name = std::string(129, 'a'); }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.spawn = glm::dvec3(0.0, kNaN, 0.0); }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.spawn = glm::dvec3(2e6, 0.0, 0.0); }), "");
  EXPECT_NE(Problem([](WorldSpec& s) { s.layout.levels = 0; }), "");  // checked even if disabled
}

TEST(WorldSpecTest, RejectsBadPrimitives) {
  const auto with = [](WorldPrimitive p) {
    return Problem([&](WorldSpec& s) { s.primitives.push_back(p); });
  };
  EXPECT_NE(with({Sphere{glm::dvec3(0.0), kNaN}}), "");
  EXPECT_NE(with({Sphere{glm::dvec3(0.0), -1.0}}), "");
  EXPECT_NE(with({Sphere{glm::dvec3(kNaN), 1.0}}), "");
  EXPECT_NE(with({Sphere{glm::dvec3(2e6, 0.0, 0.0), 1.0}}), "");
  EXPECT_NE(with({Ellipsoid{glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 1.0)}}), "");
  EXPECT_NE(with({Box{glm::dvec3(0.0), glm::dvec3(1.0, kInf, 1.0)}}), "");
  EXPECT_NE(with({Cylinder{glm::dvec3(0.0), glm::dvec3(0.0, 2.0, 0.0), 1.0, 1.0}}), "");
  EXPECT_NE(with({Cylinder{glm::dvec3(0.0), glm::dvec3(kNaN), 1.0, 1.0}}), "");
  EXPECT_NE(with({Capsule{glm::dvec3(0.0), glm::dvec3(1.0), 1e6}}), "");
  EXPECT_NE(with({Sphere{glm::dvec3(0.0), 1.0}, 1.0}), "");  // core must stay below 1
  EXPECT_NE(with({Sphere{glm::dvec3(0.0), 1.0}, -0.1}), "");
  EXPECT_NE(with({Sphere{glm::dvec3(0.0), kNaN}}).find("primitive 1:"), std::string::npos);
  EXPECT_EQ(with({Sphere{glm::dvec3(0.0), 1.0}}), "");
}

TEST(WorldSpecTest, RejectsAbsurdCounts) {
  EXPECT_NE(Problem([](WorldSpec& s) { s.primitives.clear(); }).find("no primitives"),
            std::string::npos);
  EXPECT_NE(Problem([](WorldSpec& s) {
              s.primitives.assign(kMaxWorldPrimitives + 1, {Sphere{glm::dvec3(0.0), 1.0}});
            }),
            "");
  // The layout's bound counts: 64 levels of 2000 chambers would be far too many.
  EXPECT_NE(Problem([](WorldSpec& s) {
              s.layout.enabled = true;
              s.layout.levels = 64;
              s.layout.chambers_per_level = 2000;
              s.layout.extent.y = 64 * 44.0;
            }).find("too many primitives"),
            std::string::npos);
  // Speleothems over chambers a thousand voxels across.
  EXPECT_NE(Problem([](WorldSpec& s) { s.voxel_size = 0.02; }, testing::DefaultWorldSpec())
                .find("speleothem"),
            std::string::npos);
  EXPECT_NE(Problem([](WorldSpec& s) { s.speleothems->ratio = 0.5; }, testing::DefaultWorldSpec()),
            "");
}

// Three explicit primitives, none with a seed, and speleothems: every derived default
// unset.
WorldSpec Unresolved() {
  WorldSpec spec;
  spec.seed = 0xC0FFEE;
  spec.primitives = {{Sphere{glm::dvec3(0.0), 10.0}, 0.5, true},
                     {Capsule{glm::dvec3(0.0), glm::dvec3(20.0, 0.0, 0.0), 2.0}, 0.3, false},
                     {Sphere{glm::dvec3(20.0, 0.0, 0.0), 8.0}, 0.5, true}};
  spec.speleothems = SpeleothemParams{{{5, 1.5, 3.0, 1.0}}, 1.5, 1};
  return spec;
}

TEST(WorldSpecTest, ResolveDefaultsDerivesUnsetSeedsFromTheWorldSeed) {
  const WorldSpec spec = Unresolved();
  const WorldSpec r = ResolveDefaults(spec);
  EXPECT_EQ(r.noise.seed, std::optional<uint64_t>(0xC0FFEE));
  ASSERT_EQ(r.primitives.size(), 3u);
  for (uint64_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.primitives[i].seed, std::optional<uint64_t>(HashCombine(0xC0FFEE, i))) << i;
  }
  ASSERT_TRUE(r.speleothems);
  EXPECT_EQ(r.speleothems->seed, 0xC0FFEEu);
  // Nothing else changes.
  WorldSpec unseeded = r;
  unseeded.noise.seed.reset();
  for (WorldPrimitive& p : unseeded.primitives) p.seed.reset();
  unseeded.speleothems->seed = 1;
  EXPECT_EQ(testing::SpecBits(unseeded), testing::SpecBits(spec));
  EXPECT_EQ(r.name, spec.name);
  // Another world seed, other seeds.
  WorldSpec other = spec;
  other.seed += 1;
  EXPECT_NE(ResolveDefaults(other).primitives[0].seed, r.primitives[0].seed);
  EXPECT_NE(ResolveDefaults(other).noise.seed, r.noise.seed);
}

TEST(WorldSpecTest, ResolveDefaultsKeepsSetSeedsAndIsIdempotent) {
  WorldSpec spec = Unresolved();
  spec.noise.seed = 99;
  spec.primitives[1].seed = 0;  // zero is a seed like any other, not "unset"
  const WorldSpec r = ResolveDefaults(spec);
  EXPECT_EQ(r.noise.seed, std::optional<uint64_t>(99));
  EXPECT_EQ(r.primitives[0].seed, std::optional<uint64_t>(HashCombine(0xC0FFEE, 0)));
  EXPECT_EQ(r.primitives[1].seed, std::optional<uint64_t>(0));
  EXPECT_EQ(r.primitives[2].seed, std::optional<uint64_t>(HashCombine(0xC0FFEE, 2)));
  EXPECT_EQ(testing::SpecBits(ResolveDefaults(r)), testing::SpecBits(r));
}

TEST(WorldSpecTest, ResolveDefaultsOfTheDefaultWorld) {
  // The embedded default world writes the world seed only: its noise seed derives.
  const WorldSpec& spec = testing::DefaultWorldSpec();
  EXPECT_FALSE(spec.noise.seed);
  const WorldSpec r = ResolveDefaults(spec);
  EXPECT_EQ(r.noise.seed, std::optional<uint64_t>(spec.seed));
  EXPECT_TRUE(CheckWorldSpec(r).has_value());
}

}  // namespace
}  // namespace cave
