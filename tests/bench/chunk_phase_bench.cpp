// The chunk pipeline phase by phase (common/chunk/chunk_pipeline.h) on two regions,
// each the region `cave-client generate` builds with the same box:
//   default  the default world's spawn region, 64 chunks (19 with surface):
//            --box -3 75 -213 45 123 -166
//   dense    tests/worlds/dense_tunnels.textproto, 100 chunks (47 with surface):
//            --world tests/worlds/dense_tunnels.textproto --box 17 -31 17 95 31 95
// Each phase runs on every chunk that reaches it (the surface chunks for Mesh,
// SmoothAndNormals and EncodeAndHash's non-trivial part), from a copy of a pipeline
// that ran the phases before it; the copy is not timed. `ms_per_chunk` is CPU time per
// chunk (real time for the two-thread run). Classify starts from a fresh field each iteration, so
// any cache the field keeps is cold, as in a fresh process; EndToEnd is the whole region on one
// thread (ns_per_voxel over the region's chunk voxels, start-up excluded), EndToEnd2Threads the
// same on two threads sharing the field (real time). Run:
//   build/release/bin/chunk_phase_bench
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "common/chunk/chunk_pipeline.h"
#include "common/chunk/region.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

struct Region {
  World world;
  std::vector<ChunkKey> keys;
};

Region& GetRegion(int which) {
  static std::unique_ptr<Region> regions[2];
  if (regions[which] == nullptr) {
    const std::string name =
        which == 0 ? "default"
                   : std::string(CAVE_SOURCE_DIR) + "/tests/worlds/dense_tunnels.textproto";
    const auto spec = LoadWorldSpec(name);
    if (!spec) throw std::runtime_error(spec.error());
    auto world = World::Build(*spec);
    if (!world) throw std::runtime_error(world.error());
    const glm::dvec3 lo = which == 0 ? glm::dvec3(-3, 75, -213) : glm::dvec3(17, -31, 17);
    const glm::dvec3 hi = which == 0 ? glm::dvec3(45, 123, -166) : glm::dvec3(95, 31, 95);
    std::vector<ChunkKey> keys =
        ChunksOfBox(lo, hi, world->spec().voxel_size, world->spec().chunk_size);
    regions[which] = std::make_unique<Region>(Region{std::move(*world), std::move(keys)});
  }
  return *regions[which];
}

enum Phase { kClassify, kCleanup, kOctree, kMesh, kSmooth, kEncode };

// Pipelines of every chunk that reaches `phase`, stopped just before it.
std::vector<ChunkPipeline> PipelinesBefore(const WorldField& field,
                                           const std::vector<ChunkKey>& keys, Phase phase) {
  std::vector<ChunkPipeline> out;
  for (const ChunkKey& key : keys) {
    ChunkPipeline p(field);
    p.Classify(key);
    if (phase > kCleanup) p.Cleanup();
    if (phase > kOctree) p.OctreeAndFaces();
    if (phase > kOctree && phase < kEncode && !p.has_faces()) continue;
    if (phase > kMesh && p.has_faces()) p.Mesh();
    if (phase > kSmooth && p.has_faces()) p.SmoothAndNormals();
    out.push_back(std::move(p));
  }
  return out;
}

void SetPerChunk(benchmark::State& state, size_t chunks) {
  state.counters["chunks"] = static_cast<double>(chunks);
  state.counters["ms_per_chunk"] = benchmark::Counter(
      static_cast<double>(chunks) * 1e-3,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Classify(benchmark::State& state) {
  Region& r = GetRegion(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    auto field = std::make_unique<WorldField>(r.world);
    ChunkPipeline p(*field);
    state.ResumeTiming();
    for (const ChunkKey& key : r.keys) p.Classify(key);
    benchmark::DoNotOptimize(p.window());
  }
  SetPerChunk(state, r.keys.size());
}

template <Phase kPhase>
void BM_Phase(benchmark::State& state) {
  Region& r = GetRegion(static_cast<int>(state.range(0)));
  const WorldField field(r.world);
  const std::vector<ChunkPipeline> before = PipelinesBefore(field, r.keys, kPhase);
  std::vector<ChunkPipeline> work;
  for (auto _ : state) {
    state.PauseTiming();
    work = before;
    state.ResumeTiming();
    for (ChunkPipeline& p : work) {
      if constexpr (kPhase == kCleanup) p.Cleanup();
      if constexpr (kPhase == kOctree) p.OctreeAndFaces();
      if constexpr (kPhase == kMesh) p.Mesh();
      if constexpr (kPhase == kSmooth) p.SmoothAndNormals();
      if constexpr (kPhase == kEncode) p.EncodeAndHash();
    }
  }
  SetPerChunk(state, before.size());
}

void BM_EndToEnd(benchmark::State& state) {
  Region& r = GetRegion(static_cast<int>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  // Per iteration: the threads' CPU seconds summed and the busiest thread's, and how
  // often a thread waited for a brick another was computing. On a machine that gives
  // the process two free cores, wall time is at least the busiest thread's CPU time
  // plus the waits; sum / max bounds the speedup from the work's balance.
  double cpu_sum = 0, cpu_max = 0;
  uint64_t waits = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto field = std::make_unique<WorldField>(r.world);
    state.ResumeTiming();
    std::atomic<size_t> next{0};  // chunks handed out in key order, as generate does
    std::mutex mutex;
    double sum = 0, max = 0;
    const auto work = [&] {
      ChunkPipeline p(*field);
      double cpu = 0;
      for (size_t i = next++; i < r.keys.size(); i = next++) {
        p.Run(r.keys[i]);
        cpu += p.result().stats.cpu.Total();
        benchmark::DoNotOptimize(p.result().hash);
      }
      const std::lock_guard<std::mutex> lock(mutex);
      sum += cpu;
      max = std::max(max, cpu);
    };
    if (threads == 1) {
      work();  // on the benchmark's thread, so that its CPU time is the work's
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) pool.emplace_back(work);
      for (auto& th : pool) th.join();
    }
    cpu_sum += sum;
    cpu_max += max;
    waits += field->brick_cache_stats().waits;
  }
  SetPerChunk(state, r.keys.size());
  const double n = static_cast<double>(state.iterations());
  state.counters["cpu_sum_ms"] = 1e3 * cpu_sum / n;
  state.counters["cpu_busiest_thread_ms"] = 1e3 * cpu_max / n;
  state.counters["brick_waits"] = static_cast<double>(waits) / n;
  const double voxels = static_cast<double>(r.keys.size()) *
                        std::pow(static_cast<double>(r.world.spec().chunk_size), 3);
  state.counters["ns_per_voxel"] = benchmark::Counter(
      voxels * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Arg: 0 = default, 1 = dense.
BENCHMARK(BM_Classify)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Phase<kCleanup>)->Name("BM_Cleanup")->DenseRange(0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Phase<kOctree>)
    ->Name("BM_OctreeAndFill")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Phase<kMesh>)
    ->Name("BM_FacesAndMesh")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Phase<kSmooth>)
    ->Name("BM_SmoothAndNormals")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Phase<kEncode>)
    ->Name("BM_EncodeAndHash")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EndToEnd)->ArgsProduct({{0, 1}, {1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EndToEnd)
    ->Name("BM_EndToEnd2Threads")
    ->ArgsProduct({{0, 1}, {2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cave
