// Samples per second of the noise layer (the inner loop of the distribution function).
// Points cycle through a fixed random table so nothing is constant-folded and the
// branch predictor cannot learn a single path; items/s is samples/s, and the fractal
// benchmarks also report octave_samples (samples/s times octaves, per CPU second), the
// figure to compare between the scalar FractalNoise and the SIMD NoiseBatch on each
// Highway target (BM_FractalBatch/<kind>/<target>).
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/vec3.hpp>

#include "common/noise/fractal_noise.h"
#include "common/noise/noise_batch.h"
#include "common/noise/prng.h"

namespace cave {
namespace {

constexpr size_t kPoints = 4096;  // power of two: index with & (kPoints - 1)

std::vector<glm::dvec3> RandomPoints() {
  Prng rng(2024);
  std::vector<glm::dvec3> points(kPoints);
  for (glm::dvec3& p : points) {
    p.x = (rng.Uniform01() * 2 - 1) * 100;
    p.y = (rng.Uniform01() * 2 - 1) * 100;
    p.z = (rng.Uniform01() * 2 - 1) * 100;
  }
  return points;
}

template <typename Noise>
void BM_Raw(benchmark::State& state) {
  const Noise noise(1);
  const std::vector<glm::dvec3> points = RandomPoints();
  size_t i = 0;
  for (auto _ : state) {
    const glm::dvec3& p = points[i++ & (kPoints - 1)];
    benchmark::DoNotOptimize(noise.Sample(p.x, p.y, p.z));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Raw<PerlinNoise>)->Name("BM_PerlinRaw");
BENCHMARK(BM_Raw<SimplexNoise>)->Name("BM_SimplexRaw");

void BM_Fractal(benchmark::State& state, NoiseKind kind) {
  const FractalNoise noise({kind, 1, 4.0, static_cast<int>(state.range(0))});
  const std::vector<glm::dvec3> points = RandomPoints();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(noise.Sample(points[i++ & (kPoints - 1)]));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["octave_samples"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(state.range(0)),
      benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Fractal, Perlin, NoiseKind::kPerlin)->Arg(4);
BENCHMARK_CAPTURE(BM_Fractal, Simplex, NoiseKind::kSimplex)->Arg(4);

// The same points and parameters through NoiseBatch, all 4096 per call, on one target.
void BM_FractalBatch(benchmark::State& state, NoiseKind kind, const std::string& target) {
  if (!ForceNoiseBatchTargetForTest(target)) {
    state.SkipWithError("target not available");
    return;
  }
  const int octaves = static_cast<int>(state.range(0));
  const NoiseBatch batch(FractalNoise({kind, 1, 4.0, octaves}));
  std::vector<double> x, y, z;
  for (const glm::dvec3& p : RandomPoints()) {
    x.push_back(p.x);
    y.push_back(p.y);
    z.push_back(p.z);
  }
  std::vector<double> out(kPoints);
  for (auto _ : state) {
    batch.Sample(x.data(), y.data(), z.data(), kPoints, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(NoiseBatchTargetName());
  ForceNoiseBatchTargetForTest("");
  const double samples = static_cast<double>(state.iterations()) * kPoints;
  state.SetItemsProcessed(static_cast<int64_t>(samples));
  state.counters["octave_samples"] =
      benchmark::Counter(samples * octaves, benchmark::Counter::kIsRate);
}

// One benchmark per kind and per target this machine can run, best target first.
const bool kBatchBenchmarksRegistered = [] {
  for (const NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
    for (const std::string& target : NoiseBatchTargets()) {
      const std::string name = "BM_FractalBatch/" +
                               std::string(kind == NoiseKind::kPerlin ? "Perlin" : "Simplex") +
                               "/" + target;
      benchmark::RegisterBenchmark(name.c_str(), BM_FractalBatch, kind, target)->Arg(4);
    }
  }
  return true;
}();

}  // namespace
}  // namespace cave
