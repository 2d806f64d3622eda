// Samples per second of the noise layer (the inner loop of the distribution function).
// Points cycle through a fixed random table so nothing is constant-folded and the
// branch predictor cannot learn a single path; items/s is samples/s.
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/vec3.hpp>

#include "common/noise/fractal_noise.h"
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
}
BENCHMARK_CAPTURE(BM_Fractal, Perlin, NoiseKind::kPerlin)->Arg(4);
BENCHMARK_CAPTURE(BM_Fractal, Simplex, NoiseKind::kSimplex)->Arg(4);

}  // namespace
}  // namespace cave
