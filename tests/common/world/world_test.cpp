#include "common/world/world.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <latch>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <glm/common.hpp>

#include "common/chunk/chunk_generator.h"
#include "common/noise/prng.h"
#include "common/speleothem/speleothem_field.h"
#include "common/world/cave_layout.h"
#include "tests/common/world/default_world_spec.h"
#include "tests/common/world/world_test_util.h"

namespace cave {
namespace {

// The default world, built once for the tests that only read it.
const World& DefaultWorld() {
  static const World world = [] {
    Expected<World> w = World::Build(testing::DefaultWorldSpec());
    EXPECT_TRUE(w) << w.error();
    return std::move(*w);
  }();
  return world;
}

Aabb BoundsOf(const Shape& shape) {
  Aabb b;
  ShapeBounds(shape, &b.lo, &b.hi);
  return b;
}

TEST(WorldTest, BuildRejectsABadSpec) {
  WorldSpec spec = testing::DefaultWorldSpec();
  spec.voxel_size = -1.0;
  const Expected<World> world = World::Build(spec);
  ASSERT_FALSE(world);
  EXPECT_NE(world.error().find("voxel_size"), std::string::npos);
}

TEST(WorldTest, DefaultWorldHoldsExplicitThenGeneratedPrimitives) {
  WorldSpec spec = testing::DefaultWorldSpec();
  spec.speleothems.reset();
  spec.primitives.push_back({Box{glm::dvec3(0.0, 200.0, 0.0), glm::dvec3(5.0)}, 0.0, false, 9});
  const Expected<World> world = World::Build(spec);
  ASSERT_TRUE(world) << world.error();
  const std::vector<WorldPrimitive> generated = GenerateLayout(spec.layout, spec.seed);
  ASSERT_EQ(world->primitives().size(), 1 + generated.size());
  EXPECT_EQ(testing::PrimitiveBits(world->primitives()[0]),
            testing::PrimitiveBits(spec.primitives[0]));
  for (size_t i = 0; i < generated.size(); ++i) {
    ASSERT_EQ(testing::PrimitiveBits(world->primitives()[i + 1]),
              testing::PrimitiveBits(generated[i]));
  }
  // The first chamber is the first generated primitive (the box is no chamber).
  EXPECT_EQ(world->spawn(), CorePoint(generated[0].shape));
  for (uint32_t i = 0; i < world->primitives().size(); ++i)
    EXPECT_EQ(world->Speleothems(i), nullptr);
}

TEST(WorldTest, SpawnIsInAChamberCore) {
  const World& world = DefaultWorld();
  const glm::dvec3 spawn = world.spawn();
  const bool in_core = std::any_of(
      world.primitives().begin(), world.primitives().end(), [&](const WorldPrimitive& p) {
        return p.chamber && NormalisedDistance(p.shape, spawn) < p.core;
      });
  EXPECT_TRUE(in_core);
}

TEST(WorldTest, BoundsHoldEveryPrimitiveAndSpanAKilometre) {
  const World& world = DefaultWorld();
  const Aabb& b = world.bounds();
  for (const WorldPrimitive& p : world.primitives()) {
    const Aabb pb = BoundsOf(p.shape);
    for (int i = 0; i < 3; ++i) {
      // Two voxels of margin.
      EXPECT_LE(b.lo[i], pb.lo[i] - 2.0 * world.spec().voxel_size);
      EXPECT_GE(b.hi[i], pb.hi[i] + 2.0 * world.spec().voxel_size);
    }
  }
  EXPECT_GE(b.hi.x - b.lo.x, 1000.0);
  EXPECT_GE(b.hi.z - b.lo.z, 1000.0);
}

TEST(WorldTest, PrimitivesNearEqualsBruteForce) {
  const World& world = DefaultWorld();
  std::vector<uint32_t> got;
  for (int i = -10; i <= 10; ++i) {
    // Chunk-sized boxes (16 m) along a diagonal through the world.
    const glm::dvec3 lo(i * 57.0, i * 11.0 - 8.0, -i * 43.0);
    const Aabb box{lo, lo + 16.0};
    world.PrimitivesNear(box, &got);
    std::vector<uint32_t> want;
    for (uint32_t k = 0; k < world.primitives().size(); ++k) {
      if (BoundsOf(world.primitives()[k].shape).Intersects(box)) want.push_back(k);
    }
    EXPECT_EQ(got, want) << i;
  }
}

TEST(WorldTest, EveryChamberHasSpeleothemsWithItsOwnSeed) {
  const World& world = DefaultWorld();
  size_t fields = 0;
  const SpeleothemField* previous = nullptr;
  for (uint32_t i = 0; i < world.primitives().size(); ++i) {
    const SpeleothemField* field = world.Speleothems(i);
    EXPECT_EQ(field != nullptr, world.primitives()[i].chamber) << i;
    if (!field) continue;
    ++fields;
    EXPECT_EQ(field->stalactites().size(), 39u);
    if (previous) {  // chambers differ in place and seed, so do their stalactites
      EXPECT_NE(field->stalactites()[0].radius, previous->stalactites()[0].radius);
    }
    previous = field;
  }
  EXPECT_GE(fields, 300u);
}

TEST(WorldTest, SpeleothemWallFollowsTheChamberCore) {
  // A sphere of radius 10 m with core 0.5, at 0.5 m voxels: radius 20 voxels. The
  // distribution function's wall t' = WallLevel(bias) lies at raw t = 0.5 + 0.5 *
  // WallLevel(bias); the field's ceiling over column (x, z) must sit there.
  WorldSpec spec;
  spec.voxel_size = 0.5;
  spec.bias = 0.3;
  spec.primitives.push_back({Sphere{glm::dvec3(1.0, 2.0, 3.0), 10.0}, 0.5, true, 77});
  SpeleothemParams params;
  params.families = {{400, 1.5, 3.0, 1.0}};
  spec.speleothems = params;
  const Expected<World> world = World::Build(spec);
  ASSERT_TRUE(world) << world.error();
  const SpeleothemField* field = world->Speleothems(0);
  ASSERT_NE(field, nullptr);
  const double t = 0.5 + 0.5 * WallLevel(0.3);
  const glm::dvec3 c(2.0, 4.0, 6.0);  // the centre in voxels
  int checked = 0;
  for (int z = -8; z < 8; ++z) {
    for (int x = -8; x < 8; ++x) {
      const double ceiling = field->Ceiling(x + 2, z + 6);
      if (std::isnan(ceiling)) continue;
      const double dx = x + 2 + 0.5 - c.x, dz = z + 6 + 0.5 - c.z;
      EXPECT_NEAR(ceiling, c.y + std::sqrt(t * t * 400.0 - dx * dx - dz * dz), 1e-6);
      EXPECT_NEAR(field->Floor(x + 2, z + 6), c.y - std::sqrt(t * t * 400.0 - dx * dx - dz * dz),
                  1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(WorldTest, SpeleothemFieldsAreBuiltOnFirstUseAndKept) {
  Expected<World> world = World::Build(testing::DefaultWorldSpec());
  ASSERT_TRUE(world) << world.error();
  EXPECT_EQ(world->SpeleothemFieldsBuilt(), 0u);
  uint32_t chamber = 0, passage = 0;
  while (!world->primitives()[chamber].chamber) ++chamber;
  while (world->primitives()[passage].chamber) ++passage;
  EXPECT_EQ(world->Speleothems(passage), nullptr);
  EXPECT_EQ(world->SpeleothemFieldsBuilt(), 0u);
  const SpeleothemField* field = world->Speleothems(chamber);
  ASSERT_NE(field, nullptr);
  EXPECT_EQ(world->SpeleothemFieldsBuilt(), 1u);
  EXPECT_EQ(world->Speleothems(chamber), field);
  EXPECT_EQ(world->SpeleothemFieldsBuilt(), 1u);
  // A moved world keeps its fields where they were.
  const World moved = std::move(*world);
  EXPECT_EQ(moved.Speleothems(chamber), field);
  EXPECT_EQ(moved.SpeleothemFieldsBuilt(), 1u);
}

// The stalactites of a field and its column crossings under each stalactite's centre,
// as bit patterns.
std::vector<uint64_t> FieldBits(const SpeleothemField& f) {
  std::vector<uint64_t> out;
  for (const Stalactite& s : f.stalactites()) {
    const int x = static_cast<int>(std::floor(s.centre.x));
    const int z = static_cast<int>(std::floor(s.centre.y));
    for (double v : {s.centre.x, s.centre.y, s.radius, s.scale, f.Height(x, z), f.Ceiling(x, z),
                     f.Floor(x, z), f.CeilingAnchor(x, z), f.FloorAnchor(x, z)}) {
      out.push_back(std::bit_cast<uint64_t>(v));
    }
  }
  return out;
}

TEST(WorldTest, BuildResolvesTheSpec) {
  // An explicit chamber without a seed grows the formations of the seed ResolveDefaults
  // gives it, and the world's spec and primitives carry the resolved seeds.
  WorldSpec spec;
  spec.seed = 21;
  spec.primitives.push_back({Sphere{glm::dvec3(0.0), 10.0}, 0.5, true});
  SpeleothemParams params;
  params.families = {{30, 1.5, 3.0, 1.0}};
  spec.speleothems = params;
  WorldSpec seeded = spec;
  seeded.primitives[0].seed = HashCombine(21, 0);
  WorldSpec other = spec;
  other.primitives[0].seed = HashCombine(21, 1);
  const Expected<World> world = World::Build(spec);
  const Expected<World> seeded_world = World::Build(seeded);
  const Expected<World> other_world = World::Build(other);
  ASSERT_TRUE(world && seeded_world && other_world);
  EXPECT_EQ(testing::SpecBits(world->spec()), testing::SpecBits(ResolveDefaults(spec)));
  EXPECT_EQ(world->primitives()[0].seed, std::optional<uint64_t>(HashCombine(21, 0)));
  ASSERT_NE(world->Speleothems(0), nullptr);
  EXPECT_EQ(FieldBits(*world->Speleothems(0)), FieldBits(*seeded_world->Speleothems(0)));
  EXPECT_NE(FieldBits(*world->Speleothems(0)), FieldBits(*other_world->Speleothems(0)));
}

TEST(WorldTest, ManyThreadsAskingAtOnceBuildEachFieldOnce) {
  const Expected<World> sequential = World::Build(testing::DefaultWorldSpec());
  const Expected<World> world = World::Build(testing::DefaultWorldSpec());
  ASSERT_TRUE(sequential && world);
  const uint32_t n = static_cast<uint32_t>(world->primitives().size());
  // Half the threads walk the primitives up, half down, all released at once: every
  // field is asked for by several threads at about the same time.
  constexpr int kThreads = 8;
  std::vector<std::vector<const SpeleothemField*>> seen(kThreads);
  std::latch start(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      seen[t].resize(n);
      start.arrive_and_wait();
      for (uint32_t k = 0; k < n; ++k) {
        const uint32_t i = t % 2 == 0 ? k : n - 1 - k;
        seen[t][i] = world->Speleothems(i);
      }
    });
  }
  for (std::thread& th : pool) th.join();
  size_t chambers = 0;
  for (uint32_t i = 0; i < n; ++i) {
    chambers += world->primitives()[i].chamber;
    for (int t = 0; t < kThreads; ++t) ASSERT_EQ(seen[t][i], seen[0][i]) << i;
    ASSERT_EQ(seen[0][i] != nullptr, world->primitives()[i].chamber) << i;
    if (seen[0][i]) {
      ASSERT_EQ(FieldBits(*seen[0][i]), FieldBits(*sequential->Speleothems(i))) << i;
    }
  }
  EXPECT_GE(chambers, 300u);
  EXPECT_EQ(world->SpeleothemFieldsBuilt(), chambers);
}

TEST(WorldTest, ChunksFromManyThreadsOnAFreshWorldEqualSequentialOnes) {
  // The 3 x 2 x 3 chunks around the spawn of the default world: all of them need the
  // spawn chamber's field, which none has built yet when the threads start.
  const Expected<World> fresh = World::Build(testing::DefaultWorldSpec());
  const Expected<World> reference = World::Build(testing::DefaultWorldSpec());
  ASSERT_TRUE(fresh && reference);
  const int s = fresh->spec().chunk_size;
  const ChunkKey c =
      ChunkOfVoxel(glm::ivec3(glm::floor(fresh->spawn() / fresh->spec().voxel_size)), s);
  std::vector<ChunkKey> keys;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 0; ++dy)
      for (int dx = -1; dx <= 1; ++dx) keys.push_back({c.x + dx, c.y + dy, c.z + dz});

  const WorldField reference_field(*reference);
  std::vector<uint64_t> want;
  size_t with_surface = 0;
  for (const ChunkKey& k : keys) {
    const GeneratedChunk chunk = GenerateChunk(reference_field, k);
    want.push_back(chunk.hash);
    with_surface += !chunk.mesh.empty();
  }
  EXPECT_GE(with_surface, 6u);

  constexpr size_t kThreads = 6;
  const WorldField field(*fresh);
  std::vector<uint64_t> got(keys.size());
  std::latch start(kThreads);
  std::vector<std::thread> pool;
  for (size_t t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      start.arrive_and_wait();
      for (size_t i = t; i < keys.size(); i += kThreads)
        got[i] = GenerateChunk(field, keys[i]).hash;
    });
  }
  for (std::thread& th : pool) th.join();
  for (size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(got[i], want[i]) << keys[i].ToString();
  EXPECT_EQ(fresh->SpeleothemFieldsBuilt(), reference->SpeleothemFieldsBuilt());
}

}  // namespace
}  // namespace cave
