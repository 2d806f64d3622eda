// Stalactites and stalagmites (thesis chapter 5) as a field that the distribution
// function consults for points it finds to be air (5.3, Fig. 5.4 NEW_DISTRIBUTION_METHOD:
// stone iff the original function says stone or CHECK_STALACTITE_MATERIAL does).
//
// Construction (5.1, Fig. 5.1 BUILD_VIRTUAL_HEIGHT): every family's stalactites get
// random centres in the footprint and random radii in their range, and each stalactite's
// profile h(d) (stalactite_profile.h, d measured from the cell centre) is added to a
// virtual height map with one cell per voxel column; overlaps add, as in the thesis. Only
// the cells within a stalactite's radius are visited (the thesis visits the whole map
// for every stalactite). Randomness: family i draws (x, z, radius) per stalactite, in
// that order, from Prng(HashCombine(seed, i)), so editing one family leaves the others
// in place.
//
// Ceiling and floor: the thesis's flat CEIL and FLOOR constants (Fig. 5.4) fit only a
// flat-roofed cave; a sphere's roof curves down and would bury most stalactites. Instead
// each column (x, z) takes them from the foundation, sampled at the cell centre
// (x + 0.5, z + 0.5): ceiling = the highest y in [y_lo, y_hi] where the normalised
// distance t falls to the wall level t_w = WallLevel(bias), floor = the lowest. t_w is
// where Bias(t, b) = 0.5, the median of the noise, so it is the average position of the
// noisy wall. Stalactites hang from the top of the column's highest chamber and
// stalagmites stand on the bottom of its lowest.
//
// Anchors: the thesis's stalactite test "P.y > CEIL - H" makes all space above the
// ceiling stone, filling every alcove the noise carved above the average wall. A fixed
// root depth does not guarantee that a formation reaches rock: on the default sphere
// cave (b = 0.05, 3 periods, 4 octaves) the rock above a column's t_w crossing starts up
// to 1.4 voxels higher at N = 64 and 3.3 at N = 256 (the roughness grows with N), and a
// root of max(2, h / 4) voxels left 0.1-2 % of the formations' voxels floating at
// N = 64-128, which the cleanup of thesis 3.2 then deletes. We root each column's
// formation up to its ceiling anchor, where t crosses 1 above the ceiling (the first
// such crossing met searching down from y_hi), beyond which the distribution function
// says stone whatever the noise (and down to the floor anchor, likewise, for
// stalagmites). The formation therefore always joins solid rock, and fills alcoves
// only within its own footprint and only in the foundation's noisy shell (t_w < t < 1).
// Where t < 1 still holds at the end of the range, the anchor is that end.
//
// Stone test (Fig. 5.4 CHECK_STALACTITE_MATERIAL, per column): with h the map value,
//   stalactite: ceiling - h < y <= ceiling_anchor,
//   stalagmite: floor_anchor <= y < floor + ratio * h   (5.2: stalagmites are ratio
//               times as long as their stalactites),
//   column:     if ceiling - h <= floor + ratio * h the two meet, and the whole span
//               floor_anchor <= y <= ceiling_anchor is stone (the thesis's future work,
//               6.1, names columns as a speleothem of their own).
// Columns with h == 0, outside the footprint, or without a crossing are never stone here.
//
// Thread safety: immutable after construction; IsStone() and the accessors may be
// called from any number of threads at once.
// Memory: 5 doubles (40 bytes) per footprint cell plus 32 bytes per stalactite.
#pragma once

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "common/distribution/shape.h"
#include "common/speleothem/speleothem_params.h"

namespace cave {

// The normalised distance where Bias(t, bias) = 0.5: from t^(log b / log 0.5) = 0.5,
// t_w = 0.5^(log 0.5 / log b). WallLevel(0.5) == 0.5; b = 0.05 gives about 0.852.
// Precondition (asserted): 0 < bias < 1.
double WallLevel(double bias);

// One placed stalactite. `centre` is (x, z) in world units.
struct Stalactite {
  glm::dvec2 centre{0.0};
  double radius = 0.0;
  double scale = 0.0;
};

class SpeleothemField {
 public:
  // Builds the field over the footprint cells [footprint_lo, footprint_hi) (glm .x is
  // world x, .y is world z), searching each column for the wall over y in [y_lo, y_hi]
  // (pass the foundation's bounds, so that the search sees the whole cave). The result
  // depends only on the arguments. Preconditions (asserted): CheckSpeleothemParams(params)
  // passes; 0 < wall_level < 1; footprint_lo < footprint_hi in both components with at most
  // 2^24 cells; y_lo < y_hi. The foundation is only read during construction.
  //
  // Cost: every stalactite visits the cells of its bounding square; every column with
  // h > 0 then traces the foundation down from y_hi and up from y_lo with steps of
  // (t - level) / Lipschitz (at least 1/16 voxel), and bisects each crossing: t_w to
  // kWallTolerance, t = 1 to 1/16 voxel. A stretch with t <= t_w shorter than 1/16
  // voxel along a column can be missed; the voxel lattice cannot resolve it anyway.
  //
  // `wall_level` is the normalised distance of the average wall: WallLevel(bias) for a
  // thesis foundation; a world primitive with an air core c has its wall at
  // c + WallLevel(bias) * (1 - c) of its raw distance (world_spec.h).
  SpeleothemField(const SpeleothemParams& params, const Foundation& foundation, double wall_level,
                  glm::ivec2 footprint_lo, glm::ivec2 footprint_hi, int y_lo, int y_hi);

  // Whether any column of the cells [lo, hi) (x, z) carries a formation: a conservative
  // test that lets a block of air be decided without asking IsStone per voxel.
  bool AnyFormation(glm::ivec2 lo, glm::ivec2 hi) const;

  // CHECK_STALACTITE_MATERIAL (see the file comment) for the column of cell
  // (floor(p.x), floor(p.z)). False outside the footprint and for non-finite p.
  bool IsStone(const glm::dvec3& p) const;

  // Accessors for cell (x, z), world cell coordinates. Precondition (asserted): the cell
  // is in the footprint.
  double Height(int x, int z) const;  // the virtual height map h
  // The crossings described above, or NaN where the column carries no speleothem (h ==
  // 0: not searched) or the search found no such crossing.
  double Ceiling(int x, int z) const;
  double Floor(int x, int z) const;
  double CeilingAnchor(int x, int z) const;
  double FloorAnchor(int x, int z) const;

  // Every stalactite placed, family by family in params order.
  const std::vector<Stalactite>& stalactites() const { return stalactites_; }
  double ratio() const { return ratio_; }
  double wall_level() const { return wall_level_; }

  // Bisection tolerance of Ceiling() and Floor(), in voxels.
  static constexpr double kWallTolerance = 0x1p-24;

 private:
  struct Column {
    double ceiling, floor, ceiling_anchor, floor_anchor;  // NaN: none
  };

  size_t Index(int x, int z) const;
  void AddStalactite(const Stalactite& s);

  glm::ivec2 lo_, hi_;
  double ratio_;
  double wall_level_;
  std::vector<Stalactite> stalactites_;
  std::vector<double> height_;  // row-major, x fastest
  // Summed-area table of (height_ > 0), (width + 1) x (depth + 1), for AnyFormation.
  std::vector<uint32_t> formation_sum_;
  std::vector<Column> columns_;
};

}  // namespace cave
