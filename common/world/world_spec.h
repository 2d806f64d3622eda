// The world spec: everything a chunk is a pure function of (with the generator version
// and the chunk key). Plain data; its protobuf form is proto/cave/world.proto, converted
// in proto/world_spec_convert.h (the one place that knows both).
//
// Units: metres for positions and sizes; voxels for chunk size and cleanup extent.
// y is up.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "common/base/expected.h"
#include "common/distribution/shape.h"
#include "common/noise/fractal_noise.h"
#include "common/speleothem/speleothem_params.h"

namespace cave {

// Bumped whenever any chunk's bytes change for the same spec (tests/golden holds hashes
// per version; see tests/golden/README.md for how to regenerate).
//   1: first chunked pipeline.
//   2: T-junction points found by a query over the edge's line, not by midpoint search
//      (boundary_mesh.h); alternating unit pieces of long edges split.
//   3: chunk meshes in canonical order (chunk_mesh.h CanonicalizeOrder): vertices
//      numbered by first use, triangles smallest index first, so that the compressed
//      wire encoding (chunk_codec.h) decodes to the canonical bytes exactly. Same
//      surfaces, renumbered. Also: the noise takes the spec's noise.seed (generator 2
//      used the world seed whatever noise.seed said; worlds without it are unchanged).
//   4: smoothed vertices projected onto the distribution function's surface along their
//      normals (chunk/surface_projection.h; spec surface_projection, default on). With
//      surface_projection off a chunk has generator 3's surfaces exactly (only the
//      version in its encoding differs).
inline constexpr uint32_t kGeneratorVersion = 4;

// A chamber or passage of the cave system. `core` in [0, 1) widens the part of the
// primitive that is certainly air: the normalised distance the distribution function
// sees is max(0, t - core) / (1 - core), so the inner `core` fraction of the primitive
// has t = 0, bias 0, and is air without sampling noise (DESIGN.md, Classify). core = 0
// is the thesis's t = |P - C| / R.
struct WorldPrimitive {
  Shape shape;
  double core = 0.0;
  // Chambers grow speleothems from their own seed; passages and shafts do not.
  bool chamber = false;
  // The primitive's own seed. Unset: derived from the world seed (ResolveDefaults);
  // generated primitives always have one (cave_layout.h).
  std::optional<uint64_t> seed = std::nullopt;
};

// Parameters of the layout generated from the seed: chambers on several levels joined
// by winding tunnels (and shafts between levels).
struct LayoutSpec {
  bool enabled = false;
  glm::dvec3 extent{1200.0, 240.0, 1200.0};  // metres, centred on the origin
  int levels = 4;
  int chambers_per_level = 80;
  double chamber_radius_min = 8.0, chamber_radius_max = 22.0;  // metres
  double tunnel_radius_min = 2.0, tunnel_radius_max = 3.5;     // metres
  double tunnel_winding = 0.35;        // lateral wander of tunnel midpoints, fraction of length
  int extra_connections_percent = 25;  // loops beyond the spanning tree
  int shafts_per_level = 6;            // vertical shafts joining a level to the next
};

// The parameters of the world's FractalNoise (NoiseParams), with the seed optional.
struct WorldNoise {
  NoiseKind kind = NoiseKind::kPerlin;
  std::optional<uint64_t> seed = std::nullopt;  // unset: the world seed (ResolveDefaults)
  double frequency = 0.08;                      // periods per metre
  int octaves = 4;
};

// A world as written: fields left unset (the optional seeds) take defaults that depend on
// other fields, filled in by ResolveDefaults. World::Build resolves the spec it is given,
// so a spec means the same chunks whether it was read from a file or built in code.
struct WorldSpec {
  std::string name = "unnamed";
  uint64_t seed = 1;
  double voxel_size = 0.5;  // metres per voxel edge
  int chunk_size = 32;      // voxels per chunk side, a power of two in [8, 128]
  // Noise sampled at the world position in metres.
  WorldNoise noise;
  double bias = 0.3;
  // Cleanup extent H (DESIGN.md): 6-connected components whose bounding box is under H
  // voxels on every axis are flipped, stone first, then air.
  int cleanup_extent = 8;
  int smooth_iterations = 2;
  double lambda = 0.5;
  // After smoothing, move each vertex onto the distribution function's surface along
  // its normal, within half a voxel (chunk/surface_projection.h). Off: the thesis's
  // pure Laplacian smoothing (chapter 4).
  bool surface_projection = true;
  // Speleothem families and ratio; every chamber draws its formations from its own
  // seed, so speleothems->seed is not used (ResolveDefaults sets it to the world seed).
  // Empty: none.
  std::optional<SpeleothemParams> speleothems;
  std::vector<WorldPrimitive> primitives;  // explicit primitives
  LayoutSpec layout;                       // generated primitives, if enabled
  std::optional<glm::dvec3> spawn;         // default: the centre of the first chamber
};

// Limits enforced by CheckWorldSpec. Coordinates and voxel sizes keep voxel coordinates
// (|x| / voxel_size, with primitive sizes up to 1e5 m) within int32 and noise
// coordinates within FractalNoise's range; the counts bound World::Build's work and
// memory (a speleothem cell costs 40 bytes, speleothem_field.h, so at most 320 MiB).
inline constexpr size_t kMaxWorldPrimitives = 100000;  // explicit + generated (bound)
inline constexpr double kMaxWorldCoordinate = 1e6;     // metres, every |coordinate|
inline constexpr double kMinPrimitiveSize = 0.01;      // metres, every radius / half size
inline constexpr double kMaxPrimitiveSize = 1e5;
inline constexpr double kMinVoxelSize = 0.01, kMaxVoxelSize = 100.0;  // metres
inline constexpr double kMaxPrimitiveCore = 0.99;
inline constexpr size_t kMaxSpeleothemCells = size_t{1} << 23;  // over all chambers (bound)
inline constexpr size_t kMaxWorldNameLength = 128;

// OkStatus if the spec is usable, else a failure saying what is wrong with it. Checks every number
// (finite, in range), the chunk size, counts (at most 100000 primitives, 64 levels,
// 4096 chambers per level) and each primitive's dimensions:
//  - name: 1..128 printable ASCII characters; voxel_size in [0.01, 100] m; chunk_size a
//    power of two in [8, 128]; noise kind known, frequency in (0, 1000] per metre,
//    octaves 1..16; bias in (0, 1); cleanup_extent 0..64; smooth_iterations 0..16;
//    lambda in [0, 1]; speleothems pass CheckSpeleothemParams;
//  - primitives: positions within 1e6 m of the origin, radii and half sizes in
//    [0.01, 1e5] m, cylinder axes of unit length (within 1e-9), core in [0, 0.99];
//  - the layout passes CheckLayoutSpec (cave_layout.h), even when disabled;
//  - at least one primitive (explicit, or an enabled layout), at most 100000 counting
//    the layout's bound (MaxLayoutPrimitives); with speleothems, the chambers' footprints
//    (bounded likewise for the layout) hold at most kMaxSpeleothemCells voxel columns;
//  - spawn, if set, finite and within 1e6 m of the origin.
// NaN fails every check. Unset seeds are fine: the check holds for a spec exactly when it
// holds for ResolveDefaults(spec).
Status CheckWorldSpec(const WorldSpec& spec);

// `spec` with every default that depends on other fields filled in; fields already set
// are kept, so resolving twice changes nothing. The rules (they decide chunk bytes, so
// changing one needs a new kGeneratorVersion):
//  - noise.seed: the world seed;
//  - primitives[i].seed: HashCombine(seed, i) (common/noise/prng.h), i the primitive's
//    index among the explicit primitives.
// Also speleothems->seed (if speleothems are set) becomes the world seed, so that every
// resolved spec has one value there; chunks do not depend on it.
// Pure; no precondition (CheckWorldSpec is not required).
WorldSpec ResolveDefaults(WorldSpec spec);

}  // namespace cave
