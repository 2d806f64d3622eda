// The generated part of a world (LayoutSpec): chambers on several levels, joined on each
// level by winding tunnels and between levels by shafts. The thesis builds one cave from
// a few composited primitives (3.1: shapes "connected and composited together to form
// entire cave systems"); this is the composition, at the scale of a cave system.
//
// Geometry (metres, y up, the extent centred on the origin): the extent's height is cut
// into `levels` equal bands, level 0 at the top. Every primitive of a level lies inside
// its band, and every primitive inside the extent.
//
//  - Chambers: a mix of spheres, ellipsoids and boxes (axis-aligned), placed by rejection
//    sampling so that their bounds, grown by chamber_radius_min on x and z, never meet
//    another chamber's on the level: there is rock between any two. Each chamber's
//    largest horizontal radius is uniform in [chamber_radius_min, chamber_radius_max];
//    ellipsoids and boxes are flatter (vertical radius 0.5-0.8 resp. 0.4-0.7 of it, but
//    at least tunnel_radius_max) and narrower on the other horizontal axis (0.6-1). A
//    chamber that finds no free place in kPlacementAttempts tries is left out, so a
//    crowded level has fewer than chambers_per_level.
//  - Tunnels: the Euclidean minimum spanning tree of the level's chamber centres (Prim,
//    exact, so every level is connected), plus (n - 1) * extra_connections_percent / 100
//    loops drawn from the 4-nearest-neighbour pairs not in the tree. A tunnel is a chain
//    of 3-6 capsules of one radius from chamber centre to chamber centre; its inner
//    points are displaced sideways (horizontally, perpendicular to the tunnel) by up to
//    tunnel_winding * length * sin(pi * f) at fraction f of the way, and vertically by up
//    to one radius.
//  - Shafts: between level l and l + 1, the shafts_per_level pairs (upper, lower chamber)
//    closest horizontally, each chamber in at most one pair; a shaft is a vertical
//    capsule from the upper centre down to the lower centre's height, then a capsule
//    across to the lower centre.
//
// Connectivity: every capsule starts and ends at a chamber centre or at its neighbour in
// the chain, i.e. on the axis of the next primitive, where that primitive's normalised
// distance is 0 (inside its certain-air core, world_spec.h). So the cores of each level
// form one connected region, and with shafts the levels are joined too.
//
// Output order: all chambers (level by level), then all tunnels (level by level, tree
// edges in Prim order, then loops), then all shafts. Chambers have core kChamberCore,
// tunnels and shafts kTunnelCore; primitive i has seed HashCombine(HashCombine(seed,
// kLayoutSeedSalt), i) (a salt of its own, so that no primitive seed equals a seed of the
// layout's own streams).
//
// Determinism: randomness comes from Prng streams keyed by (seed, level, purpose), so a
// level's chambers do not move when tunnel parameters change. No std:: distributions,
// ties broken by index. Cost: O(n^2) per level in the chambers per level n (milliseconds
// for hundreds), memory O(n + output).
//
// All functions are pure and thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/base/expected.h"
#include "common/world/world_spec.h"

namespace cave {

inline constexpr int kMaxLayoutLevels = 64;
inline constexpr int kMaxChambersPerLevel = 4096;
inline constexpr int kPlacementAttempts = 64;
// Certain-air fractions (world_spec.h, WorldPrimitive::core): half of a chamber, so its
// middle is open floor and the noise only roughens the outer half; under a third of a
// tunnel, so passages stay narrow and irregular but never close.
inline constexpr double kChamberCore = 0.5;
inline constexpr double kTunnelCore = 0.3;
inline constexpr uint64_t kLayoutSalt = 0x6C61796F75740000ull;      // "layout"
inline constexpr uint64_t kLayoutSeedSalt = 0x6C61796F75747364ull;  // "layoutsd"

// OkStatus if `layout` is usable, else a failure saying what is wrong with it. Checks (whether or
// not the layout is enabled): finite extent in [1, 2e6] m per axis; 1 <= levels <= 64; 1 <=
// chambers_per_level <= 4096; radii finite with 0.01 <= tunnel_radius_min <= tunnel_radius_max <=
// chamber_radius_min / 2 and chamber_radius_min <= chamber_radius_max; every chamber fits: 2 *
// chamber_radius_max <= extent.x, extent.z and extent.y / levels; tunnel_winding finite in [0, 2];
// extra_connections_percent in [0, 100]; 0 <= shafts_per_level <= chambers_per_level. NaN fails
// every check.
Status CheckLayoutSpec(const LayoutSpec& layout);

// An upper bound on GenerateLayout(layout, *).size() for a layout that passes
// CheckLayoutSpec, whatever the seed (chambers + 6 capsules per tunnel + 2 per shaft).
size_t MaxLayoutPrimitives(const LayoutSpec& layout);

// The layout's primitives (see the file comment). Depends only on the arguments
// (`seed` is the world seed), bit for bit. Precondition (asserted): CheckLayoutSpec
// passes. The `enabled` flag is not consulted.
std::vector<WorldPrimitive> GenerateLayout(const LayoutSpec& layout, uint64_t seed);

}  // namespace cave
