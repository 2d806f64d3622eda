// The wire encodings (common/chunk/chunk_codec.h) on the chunks of a world's spawn
// region: first a report of bytes per triangle (p10/p50/p90 over the chunks with
// surface) and of encode time against generation time per chunk, then Google Benchmark
// runs of decoding (bytes_per_second counts canonical bytes out) and encoding. Run:
//   build/release/bin/chunk_codec_bench [--world default|FILE] [--radius METRES]
//       [--benchmark_min_time=1]
// The region is the sphere of --radius (default 24 m, the load client's view) around the
// world's spawn point.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_encoding.h"
#include "common/chunk/chunk_generator.h"
#include "common/chunk/region.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

struct Sample {
  std::string canonical, meshopt;
  uint64_t triangles = 0;
  double generate_s = 0, encode_s = 0;
};

std::vector<Sample>& Samples() {
  static std::vector<Sample> samples;
  return samples;
}

double Seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

bool Prepare(const std::string& world_name, double radius) {
  const Expected<WorldSpec> spec = LoadWorldSpec(world_name);
  if (!spec) {
    std::fprintf(stderr, "chunk_codec_bench: %s\n", spec.error().c_str());
    return false;
  }
  const Expected<World> world = World::Build(*spec);
  if (!world) {
    std::fprintf(stderr, "chunk_codec_bench: %s\n", world.error().c_str());
    return false;
  }
  const WorldField field(*world);
  const std::vector<ChunkKey> keys =
      ChunksOfSphere(world->spawn(), radius, spec->voxel_size, spec->chunk_size);
  std::vector<double> raw_bpt, meshopt_bpt, ratio;
  double generate_total = 0, encode_total = 0;
  uint64_t canonical_total = 0, meshopt_total = 0, triangles_total = 0;
  for (const ChunkKey& k : keys) {
    const GeneratedChunk g = GenerateChunk(field, k);
    if (g.mesh.empty()) continue;
    Sample s;
    ChunkMesh m = g.mesh;
    CanonicalizeOrder(&m);  // a no-op for a generator that already does it
    s.canonical = EncodeChunk(m, kGeneratorVersion);
    s.triangles = m.triangles.size();
    s.generate_s = g.stats.cpu.Total();
    constexpr int kRepeats = 5;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kRepeats; ++i) s.meshopt = EncodeMesh(s.canonical, MeshEncoding::kMeshopt);
    s.encode_s = Seconds(t0) / kRepeats;
    const double t = static_cast<double>(s.triangles);
    raw_bpt.push_back(static_cast<double>(s.canonical.size()) / t);
    meshopt_bpt.push_back(static_cast<double>(s.meshopt.size()) / t);
    ratio.push_back(s.encode_s / s.generate_s);
    generate_total += s.generate_s;
    encode_total += s.encode_s;
    canonical_total += s.canonical.size();
    meshopt_total += s.meshopt.size();
    triangles_total += s.triangles;
    Samples().push_back(std::move(s));
  }
  std::printf(
      "world '%s', sphere of %.1f m around spawn: %zu chunks, %zu with surface, %llu "
      "triangles\n",
      spec->name.c_str(), radius, keys.size(), Samples().size(),
      static_cast<unsigned long long>(triangles_total));
  auto row = [](const char* name, const std::vector<double>& v, double all) {
    std::printf("  %-28s p10 %7.3f  p50 %7.3f  p90 %7.3f  all chunks %7.3f\n", name,
                Percentile(v, 0.1), Percentile(v, 0.5), Percentile(v, 0.9), all);
  };
  const double t = static_cast<double>(triangles_total);
  row("raw bytes/triangle", raw_bpt, static_cast<double>(canonical_total) / t);
  row("meshopt bytes/triangle", meshopt_bpt, static_cast<double>(meshopt_total) / t);
  row("encode / generate time", ratio, encode_total / generate_total);
  std::printf("  generation %.2f ms/chunk, meshopt encode %.3f ms/chunk (zstd level %d)\n",
              1e3 * generate_total / static_cast<double>(Samples().size()),
              1e3 * encode_total / static_cast<double>(Samples().size()), kMeshoptZstdLevel);
  std::fflush(stdout);
  return !Samples().empty();
}

void BM_DecodeMeshopt(benchmark::State& state) {
  uint64_t bytes = 0;
  for (auto _ : state) {
    for (const Sample& s : Samples()) {
      Expected<std::string> out = DecodeMesh(s.meshopt, MeshEncoding::kMeshopt);
      benchmark::DoNotOptimize(out->data());
      bytes += out->size();
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["chunks/s"] = benchmark::Counter(static_cast<double>(Samples().size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DecodeMeshopt)->Unit(benchmark::kMillisecond);

// What a client does with a chunk after decoding: the hash over the canonical bytes.
void BM_HashCanonical(benchmark::State& state) {
  uint64_t bytes = 0;
  for (auto _ : state) {
    for (const Sample& s : Samples()) {
      benchmark::DoNotOptimize(HashBytes(s.canonical));
      bytes += s.canonical.size();
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_HashCanonical)->Unit(benchmark::kMillisecond);

void BM_EncodeMeshopt(benchmark::State& state) {
  uint64_t bytes = 0;
  for (auto _ : state) {
    for (const Sample& s : Samples()) {
      benchmark::DoNotOptimize(EncodeMesh(s.canonical, MeshEncoding::kMeshopt).data());
      bytes += s.canonical.size();
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["chunks/s"] = benchmark::Counter(static_cast<double>(Samples().size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EncodeMeshopt)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cave

int main(int argc, char** argv) {
  std::string world = "default";
  double radius = 24.0;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--world") == 0 && i + 1 < argc) {
      world = argv[++i];
    } else if (std::strcmp(argv[i], "--radius") == 0 && i + 1 < argc) {
      radius = std::atof(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (!cave::Prepare(world, radius)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
