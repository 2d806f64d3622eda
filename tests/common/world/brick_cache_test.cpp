#include "common/world/brick_cache.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cave {
namespace {

RawBrick MixedBrick(uint32_t pattern) {
  RawBrick b;
  b.rows = std::make_unique<std::array<uint32_t, RawBrick::kRows>>();
  b.rows->fill(pattern);
  b.Compact();
  return b;
}

TEST(BrickCache, ComputesOnceAndReturnsTheSameBrick) {
  BrickCache cache(1 << 20);
  int calls = 0;
  const BrickCache::Compute compute = [&](const glm::ivec3& k) {
    ++calls;
    return MixedBrick(static_cast<uint32_t>(k.x));
  };
  bool computed = false;
  const auto a = cache.Get({5, -1, 2}, compute, &computed);
  EXPECT_TRUE(computed);
  const auto b = cache.Get({5, -1, 2}, compute, &computed);
  EXPECT_FALSE(computed);
  EXPECT_EQ(a, b);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(a->Row(3, 4), 5u);
  EXPECT_EQ(cache.stats().hits, 1u);
}

TEST(BrickCache, UniformBricksKeepNoRows) {
  const RawBrick stone = MixedBrick(~0u), air = MixedBrick(0u), mixed = MixedBrick(6u);
  EXPECT_EQ(stone.kind, RawBrick::Kind::kAllStone);
  EXPECT_EQ(air.kind, RawBrick::Kind::kAllAir);
  EXPECT_EQ(mixed.kind, RawBrick::Kind::kMixed);
  EXPECT_EQ(stone.rows, nullptr);
  EXPECT_EQ(stone.Row(0, 0), ~0u);
  EXPECT_EQ(air.Row(31, 31), 0u);
  EXPECT_LT(stone.Bytes(), mixed.Bytes());
}

TEST(BrickCache, EvictsTheLeastRecentlyUsedOverBudget) {
  const size_t one = MixedBrick(1).Bytes();
  BrickCache cache(3 * one);
  int calls = 0;
  const BrickCache::Compute compute = [&](const glm::ivec3&) {
    ++calls;
    return MixedBrick(1);
  };
  bool computed = false;
  for (int x = 0; x < 3; ++x) cache.Get({x, 0, 0}, compute, &computed);
  cache.Get({0, 0, 0}, compute, &computed);  // 0 is now the most recent
  cache.Get({3, 0, 0}, compute, &computed);  // evicts 1
  EXPECT_EQ(cache.stats().bricks, 3u);
  EXPECT_LE(cache.stats().bytes, 3 * one);
  calls = 0;
  cache.Get({0, 0, 0}, compute, &computed);
  EXPECT_FALSE(computed);
  cache.Get({1, 0, 0}, compute, &computed);
  EXPECT_TRUE(computed);
  EXPECT_EQ(calls, 1);
}

TEST(BrickCache, ConcurrentCallersShareOneComputation) {
  BrickCache cache(1 << 20);
  std::atomic<int> calls{0};
  const BrickCache::Compute compute = [&](const glm::ivec3&) {
    ++calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let the others arrive
    return MixedBrick(9);
  };
  std::vector<std::shared_ptr<const RawBrick>> got(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      bool computed = false;
      got[t] = cache.Get({1, 2, 3}, compute, &computed);
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(calls.load(), 1);
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
}

TEST(BrickCache, ANoWaitCallerSkipsABrickBeingComputed) {
  BrickCache cache(1 << 20);
  std::atomic<bool> started{false}, release{false};
  const BrickCache::Compute slow = [&](const glm::ivec3&) {
    started = true;
    while (!release) std::this_thread::yield();
    return MixedBrick(4);
  };
  std::thread computing([&] {
    bool computed = false;
    cache.Get({0, 0, 0}, slow, &computed);
  });
  while (!started) std::this_thread::yield();
  bool computed = true;
  int calls = 0;
  const BrickCache::Compute count = [&](const glm::ivec3&) {
    ++calls;
    return MixedBrick(5);
  };
  EXPECT_EQ(cache.Get({0, 0, 0}, count, false, &computed), nullptr);  // busy: skipped
  EXPECT_FALSE(computed);
  EXPECT_EQ(cache.Get({1, 0, 0}, count, false, &computed)->Row(0, 0), 5u);  // free: computed
  EXPECT_TRUE(computed);
  release = true;
  EXPECT_EQ(cache.Get({0, 0, 0}, count, true, &computed)->Row(0, 0), 4u);  // waits for it
  computing.join();
  EXPECT_EQ(calls, 1);
}

TEST(BrickCache, AZeroBudgetKeepsNothingButStillAnswers) {
  BrickCache cache(0);
  int calls = 0;
  const BrickCache::Compute compute = [&](const glm::ivec3&) {
    ++calls;
    return MixedBrick(3);
  };
  bool computed = false;
  EXPECT_EQ(cache.Get({0, 0, 0}, compute, &computed)->Row(0, 0), 3u);
  EXPECT_EQ(cache.Get({0, 0, 0}, compute, &computed)->Row(0, 0), 3u);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(cache.stats().bricks, 0u);
}

}  // namespace
}  // namespace cave
