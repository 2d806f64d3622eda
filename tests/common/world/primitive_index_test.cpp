#include "common/world/primitive_index.h"

#include <limits>

#include <gtest/gtest.h>
#include <glm/common.hpp>

#include "common/noise/prng.h"

namespace cave {
namespace {

glm::dvec3 RandomPoint(Prng& rng, const Aabb& in) {
  return in.lo + glm::dvec3(rng.Uniform01(), rng.Uniform01(), rng.Uniform01()) * (in.hi - in.lo);
}

// A box at a random place in `in` with sides up to max_side (clipped to `in`).
Aabb RandomBox(Prng& rng, const Aabb& in, double max_side) {
  const glm::dvec3 lo = RandomPoint(rng, in);
  const glm::dvec3 size = max_side * glm::dvec3(rng.Uniform01(), rng.Uniform01(), rng.Uniform01());
  return Aabb{lo, glm::min(lo + size, in.hi)};
}

std::vector<uint32_t> BruteForce(const std::vector<Aabb>& boxes, const Aabb& query) {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < boxes.size(); ++i) {
    if (boxes[i].Intersects(query)) out.push_back(i);
  }
  return out;
}

void ExpectMatchesBruteForce(const std::vector<Aabb>& boxes, const Aabb& bounds, Prng& rng,
                             double max_query_side, int queries) {
  const PrimitiveIndex index(boxes, bounds);
  std::vector<uint32_t> got;
  for (int q = 0; q < queries; ++q) {
    // Queries may stick out of the bounds.
    const Aabb grown{bounds.lo - glm::dvec3(max_query_side),
                     bounds.hi + glm::dvec3(max_query_side)};
    const Aabb query = RandomBox(rng, grown, max_query_side);
    index.Query(query, &got);
    ASSERT_EQ(got, BruteForce(boxes, query)) << q;
  }
}

TEST(PrimitiveIndexTest, QueryEqualsBruteForce) {
  Prng rng(42);
  const Aabb bounds{glm::dvec3(-600.0, -120.0, -600.0), glm::dvec3(600.0, 120.0, 600.0)};
  std::vector<Aabb> boxes;
  for (int i = 0; i < 2000; ++i) boxes.push_back(RandomBox(rng, bounds, 50.0));
  boxes.push_back(bounds);  // one huge primitive meets every cell
  ExpectMatchesBruteForce(boxes, bounds, rng, 40.0, 400);
  ExpectMatchesBruteForce(boxes, bounds, rng, 600.0, 20);
}

TEST(PrimitiveIndexTest, ClosedIntervalsOnCellBoundaries) {
  // Boxes meeting the query only at a face or corner, on exact cell boundaries.
  const Aabb bounds{glm::dvec3(0.0), glm::dvec3(64.0)};
  const std::vector<Aabb> boxes = {{glm::dvec3(0.0), glm::dvec3(16.0)},
                                   {glm::dvec3(16.0), glm::dvec3(32.0)},
                                   {glm::dvec3(32.0, 0.0, 0.0), glm::dvec3(48.0, 16.0, 16.0)}};
  const PrimitiveIndex index(boxes, bounds);
  std::vector<uint32_t> got;
  index.Query(Aabb{glm::dvec3(16.0), glm::dvec3(16.0)}, &got);
  EXPECT_EQ(got, (std::vector<uint32_t>{0, 1}));
  index.Query(Aabb{glm::dvec3(32.0, 16.0, 16.0), glm::dvec3(40.0, 17.0, 17.0)}, &got);
  EXPECT_EQ(got, (std::vector<uint32_t>{1, 2}));
  index.Query(Aabb{glm::dvec3(48.5), glm::dvec3(60.0)}, &got);
  EXPECT_TRUE(got.empty());
}

TEST(PrimitiveIndexTest, OutsideAndNaNQueriesAreEmpty) {
  const Aabb bounds{glm::dvec3(0.0), glm::dvec3(100.0)};
  const PrimitiveIndex index({bounds}, bounds);
  std::vector<uint32_t> got{7};
  index.Query(Aabb{glm::dvec3(101.0), glm::dvec3(200.0)}, &got);
  EXPECT_TRUE(got.empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  index.Query(Aabb{glm::dvec3(nan), glm::dvec3(50.0)}, &got);
  EXPECT_TRUE(got.empty());
  const double inf = std::numeric_limits<double>::infinity();
  index.Query(Aabb{glm::dvec3(-inf), glm::dvec3(inf)}, &got);
  EXPECT_EQ(got, (std::vector<uint32_t>{0}));
}

TEST(PrimitiveIndexTest, CellSizeFollowsTypicalPrimitive) {
  Prng rng(3);
  const Aabb bounds{glm::dvec3(-600.0, -120.0, -600.0), glm::dvec3(600.0, 120.0, 600.0)};
  std::vector<Aabb> boxes;
  for (int i = 0; i < 500; ++i) {
    // Whole-metre centres, so that every side is exactly 30 m.
    const glm::dvec3 c = glm::floor(RandomPoint(rng, Aabb{bounds.lo + 20.0, bounds.hi - 20.0}));
    boxes.push_back({c - 15.0, c + 15.0});
  }
  const PrimitiveIndex index(boxes, bounds);
  EXPECT_EQ(index.cell_size(), 30.0);
  EXPECT_EQ(index.dims(), glm::ivec3(40, 8, 40));
}

TEST(PrimitiveIndexTest, MemoryIsBounded) {
  Prng rng(9);
  // Tiny primitives spread over a huge world: the cell grows until the grid fits.
  const Aabb bounds{glm::dvec3(-1e6), glm::dvec3(1e6)};
  std::vector<Aabb> tiny;
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 p = RandomPoint(rng, bounds);
    tiny.push_back({p, glm::min(p + 0.01, bounds.hi)});
  }
  const PrimitiveIndex sparse(tiny, bounds);
  EXPECT_LE(sparse.cells(), PrimitiveIndex::kMaxCells);
  EXPECT_GT(sparse.cells(), PrimitiveIndex::kMaxCells / 8);  // grown no more than needed
  ExpectMatchesBruteForce(tiny, bounds, rng, 1e5, 50);

  // Many primitives that each cover most of the world: entries are capped too.
  const Aabb small{glm::dvec3(0.0), glm::dvec3(1000.0)};
  std::vector<Aabb> huge(1000, Aabb{glm::dvec3(0.0), glm::dvec3(1000.0)});
  huge.push_back({glm::dvec3(0.0), glm::dvec3(1.0)});
  for (int i = 0; i < 1000; ++i) huge.push_back({glm::dvec3(0.0), glm::dvec3(1.0)});
  const PrimitiveIndex dense(huge, small);
  EXPECT_LE(dense.entries(), PrimitiveIndex::kMaxEntries);
  ExpectMatchesBruteForce(huge, small, rng, 100.0, 20);
}

}  // namespace
}  // namespace cave
