// The tail that `fetch` and `generate` share once they hold a region's chunks: weld and
// validate them in key order (so the mesh is the same whatever order the chunks were
// made or arrived in), say how the seams are, and write the outputs a person asked
// for (--out mesh, --png picture, --stats JSON).
//
// Thread safety: pure functions, except that the writers write files.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "common/base/expected.h"
#include "common/chunk/chunk_mesh.h"
#include "common/chunk/chunk_weld.h"

namespace cave {

// One chunk of a region and the hash it came with (or was made with).
struct RegionChunk {
  const ChunkMesh* mesh = nullptr;  // not owned; must outlive AssembleRegion's call
  uint64_t hash = 0;
};

struct AssembledRegion {
  WeldedRegion welded;
  RegionReport report;
  uint64_t chunks_with_surface = 0;
  // "x,y,z": hex ("x,y,z@l" for a level-l chunk, l > 0)
  nlohmann::ordered_json chunk_hashes = nlohmann::ordered_json::object();
};

// Welds and validates `chunks`, which must be in ascending key order with distinct keys
// and one chunk size (asserted by WeldChunks). Keeps no pointer.
AssembledRegion AssembleRegion(const std::vector<RegionChunk>& chunks, double voxel_size);

// "validation: seamless (interior open edges 0, outer open edges N, non-manifold edges
// 0)"; INCOMPLETE instead of the verdict if `complete` is false.
std::string ValidationSummary(const RegionReport& report, bool complete = true);

// The seam figures of `region` under their --stats names (chunks_with_surface,
// triangles, vertices, the open and non-manifold counts, seamless, chunk_hashes).
void AddRegionStats(const AssembledRegion& region, nlohmann::ordered_json* stats);

// Where the outputs go; an unset path is not written.
struct RegionOutputPaths {
  std::optional<std::string> mesh;  // PLY, or OBJ if it ends in .obj (WriteMesh)
  std::optional<std::string> png;   // a picture from inside, around `inside`, or from
  // outside and above (CutawayCamera's viewpoint), with or without the cut-away block
  enum class View { kInside, kAbove, kCutaway } view = View::kInside;
  std::optional<std::string> stats;  // JSON (WriteJsonFile)
};

// Declares --out, --png, --view and --stats (described by `stats_help`) on `args`, and
// reads them back once parsed (failing on a --view other than inside, above, cutaway).
void AddOutputFlags(CliArgs* args, const std::string& stats_help);
Expected<RegionOutputPaths> OutputPathsOf(const CliArgs& args);

// Writes the mesh and the picture of `region`. Tries both; fails with the reasons of
// those that could not be written, one per line.
Status WriteRegionFiles(const AssembledRegion& region, const RegionOutputPaths& paths,
                        const glm::dvec3& inside);

// Writes `json` (a --stats or --json report) indented to `path`; fails with "cannot
// write PATH".
Status WriteJsonFile(const std::string& path, const nlohmann::ordered_json& json);

// 16 lower-case hex digits.
std::string HashHex(uint64_t hash);

}  // namespace cave
