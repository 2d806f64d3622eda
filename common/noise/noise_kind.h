// Which gradient noise drives the distribution function (thesis 3.1, 3.4.4).
#pragma once

#include <optional>
#include <string_view>

namespace cave {

enum class NoiseKind { kPerlin, kSimplex };

// "perlin" or "simplex" (exact, lower case); std::nullopt for anything else.
std::optional<NoiseKind> ParseNoiseKind(std::string_view name);
// Inverse of ParseNoiseKind: "perlin" or "simplex" ("unknown" for a value outside the
// enumeration). The view points to a string literal.
std::string_view NoiseKindName(NoiseKind kind);

}  // namespace cave
