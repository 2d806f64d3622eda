#include "common/noise/fractal_noise.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/common/noise/noise_test_util.h"

namespace cave {
namespace {

using testing::kGoldenPoints;

struct GoldenCase {
  NoiseParams params;
  double values[8];
};

// Recorded once with printf("%.17g") from this implementation (frequency 4); EXPECT_EQ
// compares bits.
const GoldenCase kGoldenCases[] = {
    {{NoiseKind::kPerlin, 1, 4.0, 1},
     {0.73042253987645589, 0.29018586538785029, 0.530239116996295, 0.57253425382516965,
      0.60314768171368327, 0.45475719126018382, 0.43698238344610218, 0.37691673486866506}},
    {{NoiseKind::kPerlin, 1, 4.0, 4},
     {0.60400881792076222, 0.3476155964466201, 0.44131851244919801, 0.58350960119249706,
      0.59035501775721666, 0.47313558070564338, 0.48043450180552849, 0.40444831955993932}},
    {{NoiseKind::kSimplex, 1, 4.0, 1},
     {0.48336430613419551, 0.51671657851313824, 0.79912706381573817, 0.46886903018428644,
      0.51837183248550323, 0.62746957216773069, 0.57285915124974529, 0.46693751575702275}},
    {{NoiseKind::kSimplex, 1, 4.0, 4},
     {0.48550119062271463, 0.62079411665281259, 0.65739517703853312, 0.45950783681592117,
      0.49389950423267198, 0.60429059792337769, 0.60547039390029778, 0.45373371064842322}},
    {{NoiseKind::kPerlin, 12345, 4.0, 1},
     {0.346482447071224, 0.44178752697063334, 0.49399569946115351, 0.39016327537596823,
      0.49359478850284277, 0.73386285063098255, 0.39650467095241038, 0.43589749158668961}},
    {{NoiseKind::kPerlin, 12345, 4.0, 4},
     {0.45365211001671324, 0.52447132638136285, 0.50388951462034615, 0.43575028749183076,
      0.47817119585831158, 0.64885984811975983, 0.47512680541258445, 0.45964958778006509}},
    {{NoiseKind::kSimplex, 12345, 4.0, 1},
     {0.48760902670596029, 0.47932744613698458, 0.65026417603973674, 0.58322800055912682,
      0.84299733044066905, 0.4448165090224136, 0.47395456970682515, 0.61650256415529281}},
    {{NoiseKind::kSimplex, 12345, 4.0, 4},
     {0.53394651374823032, 0.42024931639828472, 0.59710602249655342, 0.47360763670591738,
      0.74194747979239251, 0.42428078511640055, 0.56008330836971465, 0.57149728519645959}},
};

TEST(FractalNoiseTest, GoldenValues) {
  for (const GoldenCase& golden : kGoldenCases) {
    const FractalNoise noise(golden.params);
    for (size_t i = 0; i < kGoldenPoints.size(); ++i) {
      EXPECT_EQ(noise.Sample(kGoldenPoints[i]), golden.values[i])
          << NoiseKindName(golden.params.kind) << " seed " << golden.params.seed << " octaves "
          << golden.params.octaves << " point " << i;
    }
  }
}

TEST(FractalNoiseTest, GoldenValuesCatchAChangedSeed) {
  for (const GoldenCase& golden : kGoldenCases) {
    NoiseParams changed = golden.params;
    changed.seed += 1;
    const FractalNoise noise(changed);
    int matches = 0;
    for (size_t i = 0; i < kGoldenPoints.size(); ++i) {
      matches += noise.Sample(kGoldenPoints[i]) == golden.values[i];
    }
    EXPECT_EQ(matches, 0);
  }
}

std::vector<NoiseParams> VariedParams() {
  std::vector<NoiseParams> all;
  for (NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
    all.push_back({kind, 1, 4.0, 1});
    all.push_back({kind, 12345, 4.0, 4});
    all.push_back({kind, 99, 0.37, 8});
  }
  return all;
}

std::string Describe(const NoiseParams& p) {
  return std::string(NoiseKindName(p.kind)) + " seed " + std::to_string(p.seed) + " frequency " +
         std::to_string(p.frequency) + " octaves " + std::to_string(p.octaves);
}

TEST(FractalNoiseTest, RangeIsZeroOneAndWellSpread) {
  for (const NoiseParams& params : VariedParams()) {
    const FractalNoise noise(params);
    Prng rng(33);
    double lo = 1, hi = 0, sum = 0;
    constexpr int kPoints = 100000;
    for (int i = 0; i < kPoints; ++i) {
      const double v = noise.Sample(testing::RandomPoint(rng, 200.0 / params.frequency));
      ASSERT_GE(v, noise.MinValue());
      ASSERT_LE(v, noise.MaxValue());
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
    }
    // A constant or squashed noise fails here. Averaging octaves narrows the spread
    // (measured over 200k points: perlin 1 octave [0.017, 0.941], 4 octaves
    // [0.180, 0.792]; simplex 1 octave [0.0004, 0.9996], 4 octaves [0.082, 0.914]).
    const double spread = params.octaves == 1 ? 0.4 : 0.25;
    EXPECT_LT(lo, 0.5 - spread) << Describe(params);
    EXPECT_GT(hi, 0.5 + spread) << Describe(params);
    EXPECT_NEAR(sum / kPoints, 0.5, 0.01) << Describe(params);
  }
}

TEST(FractalNoiseTest, LipschitzFormula) {
  // 3.75 * 4 * 4 / (2 * (1 + 1/2 + 1/4 + 1/8)) = 16.
  EXPECT_DOUBLE_EQ(FractalNoise({NoiseKind::kPerlin, 1, 4.0, 4}).Lipschitz(), 16.0);
  // 7 * 2 * 1 / (2 * 1) = 7.
  EXPECT_DOUBLE_EQ(FractalNoise({NoiseKind::kSimplex, 1, 2.0, 1}).Lipschitz(), 7.0);
}

TEST(FractalNoiseTest, LipschitzBoundHolds) {
  for (const NoiseParams& params : VariedParams()) {
    const FractalNoise noise(params);
    const auto f = [&](const glm::dvec3& p) { return noise.Sample(p); };
    const testing::LipschitzStats stats =
        testing::MeasureLipschitz(f, noise.Lipschitz(), 125, 40000, 100.0 / params.frequency);
    EXPECT_EQ(stats.violations, 0) << Describe(params) << " max ratio " << stats.max_ratio;
    // One octave is the base noise, halved: the bound is nearly reached. More octaves
    // rarely line up their steepest slopes, so the sum bound is looser there.
    EXPECT_GT(stats.max_ratio, params.octaves == 1 ? 0.6 : 0.2) << Describe(params);
  }
}

// The octave offsets keep the lattice points (where every base noise is 0) of the
// octaves from meeting at the origin; without them Sample(0) would be exactly 0.5.
TEST(FractalNoiseTest, OctavesDoNotAlignAtTheOrigin) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    for (NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
      EXPECT_NE(FractalNoise({kind, seed, 4.0, 4}).Sample({0, 0, 0}), 0.5) << seed;
    }
  }
}

TEST(FractalNoiseTest, SeedsSelectFields) {
  for (NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
    const FractalNoise a({kind, 5, 3.0, 4});
    const FractalNoise b({kind, 5, 3.0, 4});
    const FractalNoise c({kind, 6, 3.0, 4});
    EXPECT_EQ(a.params().seed, 5u);
    EXPECT_EQ(a.params().octaves, 4);
    Prng rng(4);
    int differ = 0;
    constexpr int kPoints = 1000;
    for (int i = 0; i < kPoints; ++i) {
      const glm::dvec3 p = testing::RandomPoint(rng, 20.0);
      ASSERT_EQ(a.Sample(p), b.Sample(p));
      differ += a.Sample(p) != c.Sample(p);
    }
    EXPECT_EQ(differ, kPoints);
  }
}

// --- Same seed, same values in another process -------------------------------------

constexpr char kPrintSamplesEnv[] = "CAVE_NOISE_PRINT_SAMPLES";
constexpr char kBegin[] = "BEGIN_NOISE_SAMPLES\n";
constexpr char kEnd[] = "END_NOISE_SAMPLES\n";

// One line per sample: the 16 hex digits of the double's bits.
std::string SampleLines() {
  std::vector<glm::dvec3> points(kGoldenPoints.begin(), kGoldenPoints.end());
  Prng rng(2024);
  for (int i = 0; i < 64; ++i) points.push_back(testing::RandomPoint(rng, 1000.0));
  std::string out;
  auto append = [&](double v) {
    char line[32];
    std::snprintf(line, sizeof line, "%016llx\n",
                  static_cast<unsigned long long>(std::bit_cast<uint64_t>(v)));
    out += line;
  };
  for (uint64_t seed : {1ull, 12345ull}) {
    const PerlinNoise perlin(seed);
    const SimplexNoise simplex(seed);
    for (const glm::dvec3& p : points) {
      append(perlin.Sample(p.x, p.y, p.z));
      append(simplex.Sample(p.x, p.y, p.z));
    }
    for (NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
      const FractalNoise fractal({kind, seed, 4.0, 4});
      for (const glm::dvec3& p : points) append(fractal.Sample(p));
    }
  }
  return out;
}

// Helper run by SameValuesInAnotherProcess in a child process; skipped otherwise.
TEST(FractalNoiseProcessTest, PrintSamples) {
  if (std::getenv(kPrintSamplesEnv) == nullptr) {
    GTEST_SKIP() << "runs only as the child of SameValuesInAnotherProcess";
  }
  std::fputs(kBegin, stdout);
  std::fputs(SampleLines().c_str(), stdout);
  std::fputs(kEnd, stdout);
  std::fflush(stdout);
}

TEST(FractalNoiseProcessTest, SameValuesInAnotherProcess) {
  char exe[4096];
  const ssize_t length = readlink("/proc/self/exe", exe, sizeof exe - 1);
  ASSERT_GT(length, 0);
  const std::string path(exe, static_cast<size_t>(length));
  ASSERT_EQ(path.find('\''), std::string::npos) << "cannot quote " << path;
  // Drop variables that would make the child shard itself away or overwrite our report.
  const std::string command =
      "env -u GTEST_TOTAL_SHARDS -u GTEST_SHARD_INDEX -u GTEST_OUTPUT -u GTEST_FILTER " +
      std::string(kPrintSamplesEnv) + "=1 '" + path +
      "' --gtest_filter=FractalNoiseProcessTest.PrintSamples --gtest_color=no";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << output;

  const size_t begin = output.find(kBegin);
  const size_t end = output.find(kEnd);
  ASSERT_NE(begin, std::string::npos) << output;
  ASSERT_NE(end, std::string::npos) << output;
  const std::string child =
      output.substr(begin + sizeof kBegin - 1, end - begin - (sizeof kBegin - 1));
  const std::string expected = SampleLines();
  EXPECT_EQ(std::count(expected.begin(), expected.end(), '\n'), 2 * (2 * 72 + 2 * 72));
  EXPECT_EQ(child, expected);
}

}  // namespace
}  // namespace cave
