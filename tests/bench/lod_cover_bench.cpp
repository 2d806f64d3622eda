// LodCover and CoverOfKeys on a cover of about 4000 chunks (the size a region request
// may ask for): a 2 km x 512 m x 2 km range of 16 m chunks around a focus near its
// centre, levels 1..4 from 64, 160, 400 and 1000 m (3789 chunks, of which the balance
// keeps many finer than their distance allows).
#include <benchmark/benchmark.h>

#include "common/chunk/lod_cover.h"

namespace cave {
namespace {

constexpr double kVoxel = 0.5;
constexpr int kChunk = 32;

const ChunkRange kRange{{-64, -16, -64}, {63, 15, 63}};
const LodPolicy kPolicy{{5.0, 3.0, -7.0}, {64.0, 160.0, 400.0, 1000.0}};

void BM_LodCover(benchmark::State& state) {
  size_t n = 0;
  for (auto _ : state) {
    auto cover = LodCover(kRange, kPolicy, kVoxel, kChunk, 1 << 16);
    if (!cover) {
      state.SkipWithError(cover.error().c_str());
      return;
    }
    n = cover->size();
    benchmark::DoNotOptimize(cover->data());
  }
  state.counters["chunks"] = static_cast<double>(n);
}
BENCHMARK(BM_LodCover)->Unit(benchmark::kMillisecond);

void BM_CoverOfKeys(benchmark::State& state) {
  const auto cover = LodCover(kRange, kPolicy, kVoxel, kChunk, 1 << 16);
  if (!cover) {
    state.SkipWithError(cover.error().c_str());
    return;
  }
  std::vector<ChunkKey> keys;
  for (const CoverChunk& c : *cover) keys.push_back(c.key);
  for (auto _ : state) {
    auto replay = CoverOfKeys(keys);
    benchmark::DoNotOptimize(replay.has_value());
  }
  state.counters["chunks"] = static_cast<double>(keys.size());
}
BENCHMARK(BM_CoverOfKeys)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cave
