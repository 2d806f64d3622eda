#include "common/noise/noise_batch.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/noise/prng.h"
#include "common/world/world_spec.h"

namespace cave {
namespace {

// Points as the kernel takes them (structure of arrays).
struct Points {
  std::vector<double> x, y, z;
  void Add(double px, double py, double pz) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
  }
  size_t size() const { return x.size(); }
};

// The kernel's range (noise_batch.h): |c| * frequency * 2^(octaves - 1) + 256 < 2^50.
double RangeLimit(const NoiseParams& params) {
  return (0x1p50 - 256.0) / std::ldexp(params.frequency, params.octaves - 1);
}

// Millions of points over all the regimes the kernel must get right: random points at
// several scales (up to the world's coordinate limit), every octave's lattice planes
// hit exactly and to within a few ulps (the floor and the cell wrap), ties of the
// simplex corner ordering (equal offsets), tiny and zero coordinates of both signs, and
// coordinates up to the kernel's range limit.
Points TestPoints(const FractalNoise& noise, int random_count) {
  const NoiseParams& params = noise.params();
  Points points;
  Prng rng(params.seed * 7919 + static_cast<uint64_t>(params.octaves));
  auto uniform = [&](double extent) { return (rng.Uniform01() * 2 - 1) * extent; };
  const double world = kMaxWorldCoordinate * 1.1;  // plus a primitive's reach
  const double limit = RangeLimit(params);
  const double scales[] = {1.0, 100.0, 1e4, std::min(world, limit)};
  for (int i = 0; i < random_count; ++i) {
    const double extent = scales[i % 4];
    points.Add(uniform(extent), uniform(extent), uniform(extent));
  }
  // Lattice planes: q = p * frequency * 2^i + offset_i lands on (or next to) an integer.
  double frequency = params.frequency;
  for (int octave = 0; octave < params.octaves; ++octave) {
    const glm::dvec3& offset = noise.offset(octave);
    for (int k = 0; k < 4096; ++k) {
      const double cell = std::floor(uniform(300.0));
      double px = (cell - offset.x) / frequency;
      double py = (std::floor(uniform(300.0)) - offset.y) / frequency;
      double pz = (std::floor(uniform(300.0)) - offset.z) / frequency;
      const int ulps = k % 7 - 3;  // -3..3 ulps off the plane
      for (int u = 0; u < std::abs(ulps); ++u) {
        px = std::nextafter(px, ulps > 0 ? INFINITY : -INFINITY);
        py = std::nextafter(py, ulps > 0 ? -INFINITY : INFINITY);
      }
      points.Add(px, py, k % 2 == 0 ? pz : uniform(10.0));
    }
    frequency *= 2.0;
  }
  // Simplex ordering ties and diagonal points: two or three equal coordinates.
  for (int k = 0; k < 8192; ++k) {
    const double a = uniform(k % 2 == 0 ? 3.0 : 1e5);
    const double b = uniform(3.0);
    switch (k % 4) {
      case 0:
        points.Add(a, a, a);
        break;
      case 1:
        points.Add(a, a, b);
        break;
      case 2:
        points.Add(b, a, a);
        break;
      default:
        points.Add(a, b, a);
        break;
    }
  }
  // Tiny and zero coordinates, both signs, in every combination.
  const double tiny[] = {0.0,   -0.0,   0x1p-1074, -0x1p-1074, 1e-300, -1e-300,
                         1e-17, -1e-17, 0x1p-52,   -0x1p-52,   0.5,    -0.5};
  for (double a : tiny)
    for (double b : tiny)
      for (double c : tiny) points.Add(a, b, c);
  // Huge: up to the range limit, powers of two and just below them.
  for (double m = 1.0; m < limit; m *= 2.0) {
    points.Add(m, -m, std::nextafter(m, 0.0));
    points.Add(-std::nextafter(m, 0.0), m * 0.75, -m);
  }
  const double below = std::nextafter(limit, 0.0);
  points.Add(below, -below, below);
  points.Add(-below, below, -below);
  return points;
}

// Noise configurations the world spec can choose: both kinds, the default world's
// parameters, the extremes of octaves and frequency (CheckWorldSpec: (0, 1000], 1..16).
std::vector<NoiseParams> Configurations() {
  return {
      {NoiseKind::kPerlin, 1, 0.08, 4},      {NoiseKind::kPerlin, 12345, 4.0, 1},
      {NoiseKind::kPerlin, 99, 1000.0, 16},  {NoiseKind::kPerlin, 7, 1e-3, 7},
      {NoiseKind::kSimplex, 1, 0.08, 4},     {NoiseKind::kSimplex, 12345, 4.0, 1},
      {NoiseKind::kSimplex, 99, 1000.0, 16}, {NoiseKind::kSimplex, 7, 1e-3, 7},
  };
}

std::vector<double> ScalarReference(const FractalNoise& noise, const Points& points) {
  std::vector<double> values(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    values[i] = noise.Sample({points.x[i], points.y[i], points.z[i]});
  }
  return values;
}

// Number of values whose bits differ (so -0.0 and +0.0 differ, as do NaNs); prints the
// first few.
size_t CountBitMismatches(const std::vector<double>& expected, const std::vector<double>& actual,
                          const Points& points, const std::string& what) {
  size_t mismatches = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    if (std::bit_cast<uint64_t>(expected[i]) == std::bit_cast<uint64_t>(actual[i])) continue;
    if (++mismatches <= 3) {
      std::printf("%s: point %zu (%a, %a, %a): scalar %a, batch %a\n", what.c_str(), i, points.x[i],
                  points.y[i], points.z[i], expected[i], actual[i]);
    }
  }
  return mismatches;
}

// Restores the normal target choice however a test ends.
struct TargetGuard {
  ~TargetGuard() { ForceNoiseBatchTargetForTest(""); }
};

bool ScalarForced() {
  const char* value = std::getenv("CAVE_NOISE_SCALAR");
  return value != nullptr && value[0] != '\0' && std::string(value) != "0";
}

TEST(NoiseBatchTest, TargetsIncludeTheScalarFallback) {
  const std::vector<std::string> targets = NoiseBatchTargets();
  ASSERT_FALSE(targets.empty());
  // Highway's portable fallback: SCALAR with GCC < 12.3, EMU128 otherwise.
  const std::string fallback = targets.back();
  EXPECT_TRUE(fallback == "SCALAR" || fallback == "EMU128") << fallback;
  EXPECT_EQ(NoiseBatchTargetName(), targets.front());
  std::printf("targets:");
  for (const std::string& t : targets) std::printf(" %s", t.c_str());
  std::printf("\n");
  if (ScalarForced()) {
    EXPECT_EQ(targets, std::vector<std::string>{fallback});
  }
  EXPECT_FALSE(ForceNoiseBatchTargetForTest("NO_SUCH_TARGET"));
}

// Random points per configuration: 2^18 (about 2.4M points per target over the eight
// configurations with the structured ones); sanitizer builds, 10-20 times slower, check
// memory safety on 2^14.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomPoints = 1 << 14;
constexpr size_t kMinPointsPerTarget = 300'000;
#else
constexpr int kRandomPoints = 1 << 18;
constexpr size_t kMinPointsPerTarget = 2'000'000;
#endif

TEST(NoiseBatchTest, BitIdenticalToScalarOnEveryTarget) {
  TargetGuard guard;
  const std::vector<std::string> targets = NoiseBatchTargets();
  size_t total = 0;
  for (const NoiseParams& params : Configurations()) {
    const FractalNoise noise(params);
    const NoiseBatch batch(noise);
    const Points points = TestPoints(noise, kRandomPoints);
    const std::vector<double> expected = ScalarReference(noise, points);
    for (const std::string& target : targets) {
      ASSERT_TRUE(ForceNoiseBatchTargetForTest(target));
      ASSERT_EQ(NoiseBatchTargetName(), target);
      std::vector<double> actual(points.size());
      batch.Sample(points.x.data(), points.y.data(), points.z.data(), points.size(), actual.data());
      const std::string what = target + " " + std::string(NoiseKindName(params.kind)) + " seed " +
                               std::to_string(params.seed) + " octaves " +
                               std::to_string(params.octaves);
      EXPECT_EQ(CountBitMismatches(expected, actual, points, what), 0u) << what;
      total += points.size();
    }
  }
  std::printf("compared %zu batch values with the scalar ones\n", total);
  EXPECT_GE(total, kMinPointsPerTarget * targets.size());
}

// Every count (tails of every length), unaligned starts, and out aliasing an input.
TEST(NoiseBatchTest, AnyCountAlignmentAndAliasing) {
  TargetGuard guard;
  for (const NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
    const FractalNoise noise({kind, 3, 0.5, 3});
    const NoiseBatch batch(noise);
    Points points;
    Prng rng(5);
    for (int i = 0; i < 64; ++i) {
      points.Add(rng.Uniform01() * 50, rng.Uniform01() * -50, rng.Uniform01() * 9);
    }
    const std::vector<double> expected = ScalarReference(noise, points);
    for (const std::string& target : NoiseBatchTargets()) {
      ASSERT_TRUE(ForceNoiseBatchTargetForTest(target));
      for (size_t start = 0; start < 3; ++start) {
        for (size_t n = 0; n + start <= 40; ++n) {
          std::vector<double> out(64, -7.0);
          batch.Sample(points.x.data() + start, points.y.data() + start, points.z.data() + start, n,
                       out.data() + 1);
          EXPECT_EQ(out[0], -7.0) << target;                    // nothing written before
          EXPECT_EQ(out[n + 1], -7.0) << target << " n " << n;  // nor after
          for (size_t i = 0; i < n; ++i) {
            EXPECT_EQ(std::bit_cast<uint64_t>(out[i + 1]),
                      std::bit_cast<uint64_t>(expected[start + i]))
                << target << " start " << start << " n " << n << " i " << i;
          }
        }
      }
      std::vector<double> x = points.x;  // out == x
      batch.Sample(x.data(), points.y.data(), points.z.data(), x.size(), x.data());
      for (size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], expected[i]) << target << " " << i;
    }
  }
}

// One NoiseBatch shared by several threads (the first calls race to pick the target).
TEST(NoiseBatchTest, ConcurrentCallsShareOneBatch) {
  const FractalNoise noise({NoiseKind::kPerlin, 1, 0.08, 4});
  const NoiseBatch batch(noise);
  const Points points = TestPoints(noise, 1 << 14);
  const std::vector<double> expected = ScalarReference(noise, points);
  constexpr int kThreads = 4;
  std::vector<std::vector<double>> results(kThreads, std::vector<double>(points.size()));
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&, k] {
      batch.Sample(points.x.data(), points.y.data(), points.z.data(), points.size(),
                   results[k].data());
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int k = 0; k < kThreads; ++k) {
    EXPECT_EQ(CountBitMismatches(expected, results[k], points, "thread"), 0u) << k;
  }
}

// The comparison has teeth: it sees a one-ulp change and the sign of a zero.
TEST(NoiseBatchTest, MismatchCountSeesOneUlpAndZeroSign) {
  Points points;
  points.Add(0, 0, 0);
  points.Add(1, 1, 1);
  const std::vector<double> expected = {0.0, 0.5};
  EXPECT_EQ(CountBitMismatches(expected, {0.0, 0.5}, points, "same"), 0u);
  EXPECT_EQ(CountBitMismatches(expected, {-0.0, 0.5}, points, "zero sign"), 1u);
  EXPECT_EQ(CountBitMismatches(expected, {0.0, std::nextafter(0.5, 1.0)}, points, "ulp"), 1u);
}

// A different permutation is caught on nearly every point: the batch really reads the
// seed's tables (a kernel ignoring them could not pass the bit-identity test either).
TEST(NoiseBatchTest, DifferentSeedDiffers) {
  const FractalNoise noise({NoiseKind::kPerlin, 1, 0.08, 4});
  const FractalNoise other({NoiseKind::kPerlin, 2, 0.08, 4});
  const NoiseBatch batch(other);
  const Points points = TestPoints(noise, 4096);
  std::vector<double> actual(points.size());
  batch.Sample(points.x.data(), points.y.data(), points.z.data(), points.size(), actual.data());
  const std::vector<double> expected = ScalarReference(noise, points);
  size_t differ = 0;
  for (size_t i = 0; i < points.size(); ++i) differ += expected[i] != actual[i];
  EXPECT_GT(differ, points.size() * 9 / 10);
}

}  // namespace
}  // namespace cave
