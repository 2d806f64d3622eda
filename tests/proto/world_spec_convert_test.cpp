#include "proto/world_spec_convert.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "common/noise/prng.h"
#include "common/world/world.h"
#include "tests/common/base/failure_reason.h"
#include "tests/common/world/world_test_util.h"

namespace cave {
namespace {

using testing::FailureReason;
using testing::SpecBits;

// A spec with every field away from its default and every primitive kind.
WorldSpec Everything() {
  WorldSpec s;
  s.name = "every field";
  s.seed = 0xFEEDFACECAFEBEEFull;
  s.voxel_size = 0.25;
  s.chunk_size = 64;
  s.noise = {NoiseKind::kSimplex, 99, 0.1234567, 5};  // its own seed
  s.bias = 0.123;
  s.cleanup_extent = 5;
  s.smooth_iterations = 3;
  s.lambda = 0.7;
  s.surface_projection = false;
  SpeleothemParams params;
  params.families = {{10, 1.5, 2.5, 3.0}, {0, 2.0, 2.0, 0.5}};
  params.ratio = 2.25;
  s.speleothems = params;
  s.primitives = {
      {Sphere{glm::dvec3(1.0, -2.0, 3.5), 10.0 / 3.0}, 0.5, true, 11},
      {Ellipsoid{glm::dvec3(-4.0), glm::dvec3(1.0, 2.0, 3.0)}, 0.0, false, 12},
      {Box{glm::dvec3(0.1, 0.2, 0.3), glm::dvec3(4.0, 5.0, 6.0)}, 0.2, true, 13},
      {Cylinder{glm::dvec3(7.0), glm::normalize(glm::dvec3(1.0, 2.0, 3.0)), 8.0, 1.5}, 0.3, false,
       14},
      {Capsule{glm::dvec3(0.0), glm::dvec3(10.0, -1.0, 2.0), 2.5}, 0.1, false, 0},
      {Sphere{glm::dvec3(-9.0), 2.0}, 0.0, true, std::nullopt},  // seed left to ResolveDefaults
  };
  s.layout.enabled = true;
  s.layout.extent = {500.0, 100.0, 400.0};
  s.layout.levels = 2;
  s.layout.chambers_per_level = 20;
  s.layout.chamber_radius_min = 9.0;
  s.layout.chamber_radius_max = 20.0;
  s.layout.tunnel_radius_min = 1.25;
  s.layout.tunnel_radius_max = 4.0;
  s.layout.tunnel_winding = 0.5;
  s.layout.extra_connections_percent = 40;
  s.layout.shafts_per_level = 3;
  s.spawn = glm::dvec3(1.0, 2.0, 3.0);
  return s;
}

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CAVE_TEST_TMPDIR) / "world_spec_convert";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(WorldSpecConvertTest, RoundTripsEveryField) {
  const WorldSpec spec = Everything();
  ASSERT_TRUE(CheckWorldSpec(spec).has_value());
  std::string error;
  const Expected<WorldSpec> back = WorldSpecFromProto(WorldSpecToProto(spec));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->name, spec.name);
  EXPECT_EQ(SpecBits(*back), SpecBits(spec));

  // Through the wire form too.
  pb::WorldSpec parsed;
  ASSERT_TRUE(parsed.ParseFromString(WorldSpecToProto(spec).SerializeAsString()));
  const Expected<WorldSpec> wire = WorldSpecFromProto(parsed);
  ASSERT_TRUE(wire) << wire.error();
  EXPECT_EQ(SpecBits(*wire), SpecBits(spec));
}

TEST(WorldSpecConvertTest, AbsentFieldsTakeTheDomainDefaultsAndSeedsStayUnset) {
  std::string error;
  const Expected<WorldSpec> s = ParseWorldSpecText(
      "seed: 5\nprimitives { sphere { radius: 4 } chamber: true }\n"
      "primitives { cylinder { half_length: 2 radius: 1 } seed: 0 }\n");
  ASSERT_TRUE(s) << s.error();
  WorldSpec want;
  want.seed = 5;
  want.primitives = {
      {Sphere{glm::dvec3(0.0), 4.0}, 0.0, true, std::nullopt},
      {Cylinder{glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0), 2.0, 1.0}, 0.0, false, 0}};
  EXPECT_EQ(s->name, "unnamed");
  EXPECT_EQ(SpecBits(*s), SpecBits(want));
  // What World::Build then compiles (world_spec.h has the rules; tested in common/).
  const WorldSpec resolved = ResolveDefaults(*s);
  EXPECT_EQ(resolved.noise.seed, std::optional<uint64_t>(5));
  EXPECT_EQ(resolved.primitives[0].seed, std::optional<uint64_t>(HashCombine(5, 0)));
  EXPECT_EQ(resolved.primitives[1].seed, std::optional<uint64_t>(0));
}

TEST(WorldSpecConvertTest, LayoutMessageEnablesTheLayoutWithDefaults) {
  std::string error;
  Expected<WorldSpec> s = ParseWorldSpecText("layout { levels: 2 }");
  ASSERT_TRUE(s) << s.error();
  WorldSpec want;
  want.layout.enabled = true;
  want.layout.levels = 2;
  EXPECT_EQ(SpecBits(*s), SpecBits(want));
  s = ParseWorldSpecText("layout { enabled: false } primitives { sphere { radius: 1 } }");
  ASSERT_TRUE(s) << s.error();
  EXPECT_FALSE(s->layout.enabled);
}

TEST(WorldSpecConvertTest, CylinderAxisIsNormalised) {
  std::string error;
  Expected<WorldSpec> s =
      ParseWorldSpecText("primitives { cylinder { axis { x: 3 z: 4 } half_length: 2 radius: 1 } }");
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(std::get<Cylinder>(s->primitives[0].shape).axis, glm::dvec3(0.6, 0.0, 0.8));
  s = ParseWorldSpecText("primitives { cylinder { axis { } half_length: 2 radius: 1 } }");
  ASSERT_FALSE(s);
  error = s.error();
  EXPECT_NE(error.find("primitive 0: cylinder axis"), std::string::npos) << error;
}

TEST(WorldSpecConvertTest, DefaultWorldMatchesItsDescription) {
  std::string error;
  const Expected<WorldSpec> spec = LoadWorldSpec("default");
  ASSERT_TRUE(spec) << spec.error();
  EXPECT_EQ(spec->name, "default");
  EXPECT_TRUE(spec->layout.enabled);
  EXPECT_TRUE(spec->speleothems);

  const Expected<World> world = World::Build(*spec);
  ASSERT_TRUE(world) << world.error();
  const auto& prims = world->primitives();
  EXPECT_GE(std::count_if(prims.begin(), prims.end(), [](const auto& p) { return p.chamber; }),
            300);
  EXPECT_GE(world->bounds().hi.x - world->bounds().lo.x, 1000.0);
  EXPECT_GE(world->bounds().hi.z - world->bounds().lo.z, 1000.0);
  EXPECT_TRUE(std::any_of(prims.begin(), prims.end(), [&](const WorldPrimitive& p) {
    return p.chamber && NormalisedDistance(p.shape, world->spawn()) < p.core;
  }));
}

TEST(WorldSpecConvertTest, ParseErrorsNameTheLine) {
  std::string error;
  error = FailureReason(ParseWorldSpecText("seed: 1\nvoxel_size: abc\n"));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("line 2, column 13"), std::string::npos) << error;
  error = FailureReason(ParseWorldSpecText("seed: 1\n\nno_such_field: 3\n"));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("line 3"), std::string::npos) << error;
  EXPECT_NE(error.find("no_such_field"), std::string::npos) << error;
}

TEST(WorldSpecConvertTest, RejectsUntrustedValues) {
  std::string error;
  error = FailureReason(ParseWorldSpecText("voxel_size: nan layout { }"));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("voxel_size"), std::string::npos) << error;
  error = FailureReason(ParseWorldSpecText("layout { chamber_radius { max: inf } }"));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("chamber radii"), std::string::npos) << error;
  error = FailureReason(ParseWorldSpecText("chunk_size: 33 layout { }"));
  EXPECT_FALSE(error.empty());
  error = FailureReason(ParseWorldSpecText("primitives { core: 0.5 }"));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("primitive 0: no shape"), std::string::npos) << error;
  error = FailureReason(ParseWorldSpecText(""));
  EXPECT_FALSE(error.empty());  // nothing to generate
  EXPECT_NE(error.find("no primitives"), std::string::npos) << error;

  pb::WorldSpec proto = WorldSpecToProto(Everything());
  proto.mutable_noise()->set_kind(static_cast<pb::NoiseKind>(7));
  error = FailureReason(WorldSpecFromProto(proto));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("unknown kind 7"), std::string::npos) << error;
  proto = WorldSpecToProto(Everything());
  for (int i = 0; i <= kMaxSpeleothemFamilies; ++i) proto.mutable_speleothems()->add_families();
  error = FailureReason(WorldSpecFromProto(proto));
  EXPECT_FALSE(error.empty());
}

TEST(WorldSpecConvertTest, LoadsFiles) {
  const std::string path = TempPath("default_copy.textproto");
  WriteFile(path, std::string(DefaultWorldText()));
  std::string error;
  const Expected<WorldSpec> from_file = LoadWorldSpec(path);
  ASSERT_TRUE(from_file) << from_file.error();
  EXPECT_EQ(SpecBits(*from_file), SpecBits(*LoadWorldSpec("default")));

  const std::string bad = TempPath("bad.textproto");
  WriteFile(bad, "seed: 1\nbias: 2\nlayout { }\n");
  error = FailureReason(LoadWorldSpec(bad));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error.rfind(bad + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("bias"), std::string::npos) << error;
}

TEST(WorldSpecConvertTest, FileErrors) {
  std::string error;
  const std::string missing = TempPath("does_not_exist.textproto");
  error = FailureReason(LoadWorldSpec(missing));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find(missing), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;

  error = FailureReason(LoadWorldSpec(TempPath("")));
  EXPECT_FALSE(error.empty());  // the directory itself
  EXPECT_NE(error.find("directory"), std::string::npos) << error;

  // One byte over the cap: rejected before parsing (the text is a valid comment).
  const std::string big = TempPath("big.textproto");
  WriteFile(big, "layout { }\n#" + std::string(kMaxWorldFileBytes - 11, 'x'));
  ASSERT_EQ(std::filesystem::file_size(big), kMaxWorldFileBytes + 1);
  error = FailureReason(LoadWorldSpec(big));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("larger than"), std::string::npos) << error;
  // At the cap it parses.
  std::filesystem::resize_file(big, kMaxWorldFileBytes);
  EXPECT_EQ(FailureReason(LoadWorldSpec(big)), "");
  std::filesystem::remove(big);
}

}  // namespace
}  // namespace cave
