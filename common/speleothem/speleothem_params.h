// Parameters of the stalactites and stalagmites of thesis chapter 5: families of
// stalactites that share a radius range and a scale (5.1: "several different types of
// stalactites can be merged together with different radius ranges and scales"), and the
// stalagmite/stalactite length ratio (5.2). Plain values; the functions are pure and
// thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/base/expected.h"

namespace cave {

// `count` stalactites with radii uniform in [min_radius, max_radius] (voxels, i.e. world
// units) and the `scale` of eq. 5.1.
struct SpeleothemFamily {
  int count = 0;
  double min_radius = 0.0;
  double max_radius = 0.0;
  double scale = 0.0;
};

struct SpeleothemParams {
  std::vector<SpeleothemFamily> families;
  // Stalagmite length / stalactite length (5.2: "ratio should be set to a value larger
  // than 1"; Fig. 5.3 uses 1.5).
  double ratio = 1.5;
  uint64_t seed = 1;
};

// Limits enforced by CheckSpeleothemParams. The radius floor keeps R > 1, where the
// profile of eq. 5.1 is defined (stalactite_profile.h) and a stalactite still covers a
// few cells; the caps only bound the work (a family costs count * pi * max_radius^2
// cell updates at most).
inline constexpr int kMaxSpeleothemFamilies = 16;
inline constexpr int kMaxStalactitesPerFamily = 10000;
inline constexpr double kMinStalactiteRadius = 1.5;
inline constexpr double kMaxStalactiteRadius = 1e4;
inline constexpr double kMaxStalactiteScale = 1e3;
inline constexpr double kMaxStalagmiteRatio = 10.0;

// OkStatus if `params` are usable, else a failure saying what is wrong with them:
// at most kMaxSpeleothemFamilies families; each with 0 <= count <= 10000, finite radii
// with 1.5 <= min_radius <= max_radius <= 1e4, finite scale in (0, 1e3]; ratio finite in
// (1, 10]. NaN fails every check.
Status CheckSpeleothemParams(const SpeleothemParams& params);

// Defaults for a cave whose footprint is `horizontal_size` voxels across, after Fig. 5.6,
// which combines stocky stalactites (r 20-50, scale 0.5) as a "foundation" with medium
// (r 10-20, scale 1) and slender ones (r 5-10, scale 10) for detail on a large map. We
// read that map as 500 across, so its radii are 1-10 % of the map width, and keep those
// fractions (floored at 1.5 voxels, with each family's max/min radius ratio kept). Each
// family's scale is then chosen so that its largest stalactite keeps a fixed length /
// radius ratio whatever the size (eq. 5.1 is not scale-invariant: l grows like
// r^(4/3)): 1.2 and 1.6 for the stocky and medium families, as in Fig. 5.6, but 5 rather
// than Fig. 5.6's 11 for the slender one, since a stalactite and its stalagmite span
// (1 + ratio) times the stalactite's length and a sphere-like cave is only about as tall
// as it is wide. Counts make each family's discs cover a fixed fraction of the
// footprint's area on average (capped at 10000). The result passes
// CheckSpeleothemParams. Precondition (asserted): 1 <= horizontal_size <= 1e5.
SpeleothemParams DefaultSpeleothemParams(double horizontal_size, uint64_t seed);

}  // namespace cave
