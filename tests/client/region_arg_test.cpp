#include "client/region_arg.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cave {
namespace {

namespace p = protocol;

// argv for SplitRegionArg: "prog" then `args` (the strings must outlive the call).
std::vector<char*> Argv(std::vector<std::string>& args) {
  std::vector<char*> out;
  for (std::string& a : args) out.push_back(a.data());
  return out;
}

Expected<RegionArgs> Split(std::vector<std::string> args, bool allow_sphere = true) {
  static std::vector<std::string> keep;
  keep = std::move(args);
  keep.insert(keep.begin(), "prog");
  std::vector<char*> argv = Argv(keep);
  return SplitRegionArg(static_cast<int>(argv.size()), argv.data(), 1, allow_sphere);
}

TEST(RegionArgTest, TakesTheBoxOutAndKeepsTheRestInOrder) {
  const Expected<RegionArgs> r =
      Split({"--quiet", "--box", "4", "-1", "2", "0", "5", "-3", "--out", "x.ply"});
  ASSERT_TRUE(r) << r.error();
  ASSERT_TRUE(r->region);
  EXPECT_EQ(r->region->kind, p::RegionRequest::Kind::kBox);
  ASSERT_EQ(r->rest.size(), 4u);
  EXPECT_STREQ(r->rest[0], "prog");
  EXPECT_STREQ(r->rest[1], "--quiet");
  EXPECT_STREQ(r->rest[2], "--out");
  EXPECT_STREQ(r->rest[3], "x.ply");
  // Corners in any order: the request's box is ordered per axis.
  const p::RegionRequest request = RequestOf(*r->region, 7);
  EXPECT_EQ(request.request_id, 7u);
  EXPECT_EQ(request.box_min, glm::dvec3(0, -1, -3));
  EXPECT_EQ(request.box_max, glm::dvec3(4, 5, 2));
  EXPECT_EQ(InsideOf(request), glm::dvec3(2, 2, -0.5));
}

TEST(RegionArgTest, TakesASphereWhereAllowed) {
  const Expected<RegionArgs> r = Split({"--sphere", "1", "2", "3", "4.5"});
  ASSERT_TRUE(r) << r.error();
  const p::RegionRequest request = RequestOf(*r->region, 1);
  EXPECT_EQ(request.kind, p::RegionRequest::Kind::kSphere);
  EXPECT_EQ(request.centre, glm::dvec3(1, 2, 3));
  EXPECT_EQ(request.radius, 4.5);
  EXPECT_EQ(InsideOf(request), glm::dvec3(1, 2, 3));
  // Where spheres are not taken, --sphere is left for the flag parser to refuse.
  const Expected<RegionArgs> box_only = Split({"--sphere", "1", "2", "3", "4"}, false);
  ASSERT_TRUE(box_only);
  EXPECT_FALSE(box_only->region);
  EXPECT_EQ(box_only->rest.size(), 6u);
}

TEST(RegionArgTest, RefusesMalformedRegionsWithAReason) {
  EXPECT_EQ(Split({"--box", "1", "2", "3"}).error(), "--box needs 6 numbers");
  EXPECT_EQ(Split({"--box", "1", "2", "3", "4", "5", "x"}).error(),
            "--box expects finite numbers, got 'x'");
  EXPECT_EQ(Split({"--box", "1", "2", "3", "4", "5", "inf"}).error(),
            "--box expects finite numbers, got 'inf'");
  EXPECT_EQ(Split({"--sphere", "1", "2", "3", "0"}).error(), "--sphere needs a positive radius");
  EXPECT_EQ(Split({"--sphere", "1", "2", "3", "1", "--box", "0", "0", "0", "1", "1", "1"}).error(),
            "give one --box or one --sphere");
  EXPECT_EQ(
      Split({"--box", "0", "0", "0", "1", "1", "1", "--box", "0", "0", "0", "1", "1", "1"}, false)
          .error(),
      "give one --box");
}

// --lod and --focus: comma-separated finite numbers into the request; anything else is
// refused with the flag's name.
Expected<p::RegionRequest> WithLodFlags(std::vector<std::string> args) {
  CliArgs flags;
  AddLodFlags(&flags);
  args.insert(args.begin(), "prog");
  std::vector<char*> argv = Argv(args);
  if (Status parsed = flags.Parse(static_cast<int>(argv.size()), argv.data(), 1); !parsed) {
    return Unexpected(parsed.error());
  }
  p::RegionRequest request;
  if (Status read = ReadLodFlags(flags, &request); !read) return Unexpected(read.error());
  return request;
}

TEST(RegionArgTest, LodFlagsFillThePolicyAndTheFocus) {
  const Expected<p::RegionRequest> r = WithLodFlags({"--lod", "20,40.5,1e3", "--focus", "1,-2,3"});
  ASSERT_TRUE(r) << r.error();
  ASSERT_TRUE(r->lod);
  EXPECT_EQ(*r->lod, (std::vector<double>{20, 40.5, 1000}));
  EXPECT_EQ(r->focus, glm::dvec3(1, -2, 3));
  const Expected<p::RegionRequest> none = WithLodFlags({});
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->lod);
  EXPECT_FALSE(none->focus);
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--lod", "20,,40"},
                                              {"--lod", "20,x"},
                                              {"--lod", "inf"},
                                              {"--lod", ""},
                                              {"--focus", "1,2"},
                                              {"--focus", "1,2,nan"}}) {
    const Expected<p::RegionRequest> refused = WithLodFlags(bad);
    ASSERT_FALSE(refused) << bad[0] << " " << bad[1];
    EXPECT_NE(refused.error().find(bad[0]), std::string::npos) << refused.error();
  }
}

}  // namespace
}  // namespace cave
