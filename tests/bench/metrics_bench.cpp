// What the server's instrumentation costs on its hot paths (server/server_stats.h,
// server/histogram.h) and what one scrape costs (server/metrics.h). Run:
//
//   build/release/bin/metrics_bench
//
// Per sent chunk the server does one CountChunkSent (two relaxed fetch_adds) and, for
// the first chunk of a request, one Observe; per generated chunk ObserveGeneration
// (eight Observes). Compare with the ~40 ms of generating a chunk and the tens of
// microseconds of framing and writing one from the cache.
#include <benchmark/benchmark.h>

#include "server/metrics.h"
#include "server/server_stats.h"

namespace cave {
namespace {

ServerStats& Stats() {
  static ServerStats stats;
  return stats;
}

void BM_CountChunkSent(benchmark::State& state) {
  for (auto _ : state) Stats().CountChunkSent(WireEncoding::kRaw, 4096);
}
BENCHMARK(BM_CountChunkSent)->Threads(1)->Threads(2)->Threads(4);

void BM_HistogramObserve(benchmark::State& state) {
  double v = 0.0001;
  for (auto _ : state) {
    Stats().region_latency.Observe(v);
    v = v < 100 ? v * 1.7 : 0.0001;  // walk over the buckets
  }
}
BENCHMARK(BM_HistogramObserve)->Threads(1)->Threads(2)->Threads(4);

void BM_ObserveGeneration(benchmark::State& state) {
  ChunkStats c;
  c.seconds_classify = 0.01;
  c.seconds_cleanup = 0.004;
  c.seconds_octree = 0.003;
  c.seconds_mesh = 0.008;
  c.seconds_smooth = 0.012;
  c.seconds = 0.04;
  c.triangles = 2000;
  for (auto _ : state) Stats().ObserveGeneration(c, 0.0003, 30000);
}
BENCHMARK(BM_ObserveGeneration)->Threads(1)->Threads(2);

void BM_RenderMetrics(benchmark::State& state) {
  protocol::WorldInfo world;
  world.world_name = "default";
  MetricsView view;
  view.stats = &Stats();
  view.world = &world;
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = RenderMetrics(view);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RenderMetrics);

}  // namespace
}  // namespace cave
