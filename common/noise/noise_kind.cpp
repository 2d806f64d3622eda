#include "common/noise/noise_kind.h"

namespace cave {

std::optional<NoiseKind> ParseNoiseKind(std::string_view name) {
  if (name == "perlin") return NoiseKind::kPerlin;
  if (name == "simplex") return NoiseKind::kSimplex;
  return std::nullopt;
}

std::string_view NoiseKindName(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::kPerlin:
      return "perlin";
    case NoiseKind::kSimplex:
      return "simplex";
  }
  return "unknown";  // unreachable for valid enumerators
}

}  // namespace cave
