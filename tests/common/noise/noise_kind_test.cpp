#include "common/noise/noise_kind.h"

#include <gtest/gtest.h>

namespace cave {
namespace {

TEST(NoiseKindTest, ParseAndNameRoundTrip) {
  for (NoiseKind kind : {NoiseKind::kPerlin, NoiseKind::kSimplex}) {
    EXPECT_EQ(ParseNoiseKind(NoiseKindName(kind)), kind);
  }
  EXPECT_EQ(NoiseKindName(NoiseKind::kPerlin), "perlin");
  EXPECT_EQ(NoiseKindName(NoiseKind::kSimplex), "simplex");
}

TEST(NoiseKindTest, RejectsOtherNames) {
  for (const char* name : {"", "Perlin", "SIMPLEX", "simplex ", "wavelet", "perl"}) {
    EXPECT_EQ(ParseNoiseKind(name), std::nullopt) << name;
  }
}

}  // namespace
}  // namespace cave
