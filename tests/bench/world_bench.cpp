// Start-up of the embedded default world: what every `cave-client generate`, client-side
// check and server start pays before its first chunk. Run:
//   build/release/bin/world_bench --benchmark_min_time=1
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <benchmark/benchmark.h>
#include <glm/common.hpp>

#include "common/chunk/chunk_generator.h"
#include "common/world/cave_layout.h"
#include "common/world/world.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

WorldSpec DefaultSpec() {
  Expected<WorldSpec> spec = LoadWorldSpec("default");
  if (!spec) {
    std::fprintf(stderr, "default world: %s\n", spec.error().c_str());
    std::abort();
  }
  return *spec;
}

World MustBuild(const WorldSpec& spec) {
  Expected<World> world = World::Build(spec);
  if (!world) {
    std::fprintf(stderr, "World::Build: %s\n", world.error().c_str());
    std::abort();
  }
  return std::move(*world);
}

// Parsing the embedded text (protobuf text format) into a checked spec.
void BM_LoadDefaultSpec(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(DefaultSpec());
}
BENCHMARK(BM_LoadDefaultSpec)->Unit(benchmark::kMillisecond);

// The layout alone (chambers, tunnels, shafts): part of World::Build.
void BM_GenerateDefaultLayout(benchmark::State& state) {
  const WorldSpec spec = DefaultSpec();
  for (auto _ : state) benchmark::DoNotOptimize(GenerateLayout(spec.layout, spec.seed));
}
BENCHMARK(BM_GenerateDefaultLayout)->Unit(benchmark::kMillisecond);

// World::Build of the default world: the start-up cost before any chunk.
void BM_BuildDefaultWorld(benchmark::State& state) {
  const WorldSpec spec = DefaultSpec();
  for (auto _ : state) benchmark::DoNotOptimize(MustBuild(spec));
}
BENCHMARK(BM_BuildDefaultWorld)->Unit(benchmark::kMillisecond);

// Build, then every chamber's speleothem field (built lazily on first use): the work
// that World::Build did up front when it built them all eagerly.
void BM_BuildDefaultWorldAndEveryField(benchmark::State& state) {
  const WorldSpec spec = DefaultSpec();
  size_t fields = 0;
  for (auto _ : state) {
    const World world = MustBuild(spec);
    for (uint32_t i = 0; i < world.primitives().size(); ++i) {
      benchmark::DoNotOptimize(world.Speleothems(i));
    }
    fields = world.SpeleothemFieldsBuilt();
  }
  state.counters["fields"] = static_cast<double>(fields);
}
BENCHMARK(BM_BuildDefaultWorldAndEveryField)->Unit(benchmark::kMillisecond);

// Build, then the chunk holding the spawn point: the time to a user's first chunk.
void BM_BuildAndSpawnChunk(benchmark::State& state) {
  const WorldSpec spec = DefaultSpec();
  for (auto _ : state) {
    const World world = MustBuild(spec);
    const WorldField field(world);
    const glm::dvec3 spawn_voxel = world.spawn() / spec.voxel_size;
    const ChunkKey key = ChunkOfVoxel(glm::ivec3(glm::floor(spawn_voxel)), spec.chunk_size);
    benchmark::DoNotOptimize(GenerateChunk(field, key).hash);
  }
}
BENCHMARK(BM_BuildAndSpawnChunk)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cave
