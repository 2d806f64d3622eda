// The region a command names on its command line: `--box X0 Y0 Z0 X1 Y1 Z1` (corners in
// any order) or `--sphere X Y Z R`, in metres, and the RegionRequest it stands for.
// `fetch` takes either, `generate` a box; both then find the region's chunks with the
// server's own rule (common/protocol/region_chunks.h).
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "client/cli_args.h"
#include "common/base/expected.h"
#include "common/protocol/messages.h"

namespace cave {

struct RegionArg {
  protocol::RegionRequest::Kind kind = protocol::RegionRequest::Kind::kBox;
  double v[6] = {0, 0, 0, 0, 0, 0};  // box: X0 Y0 Z0 X1 Y1 Z1; sphere: X Y Z R
};

// What SplitRegionArg found: the region (if one was given) and every other argument,
// in order, with argv[0] in front (ready for CliArgs::Parse from index 1).
struct RegionArgs {
  std::optional<RegionArg> region;
  std::vector<char*> rest;
};

// Takes `--box` (and `--sphere` if `allow_sphere`) with their numbers out of
// argv[first..argc) (they take several values, which the flag parser cannot). Fails with
// the reason when a flag lacks its numbers, a number is not finite, two regions are
// given, or a sphere's radius is not positive. The returned pointers point into argv.
Expected<RegionArgs> SplitRegionArg(int argc, char** argv, int first, bool allow_sphere);

// The request for `region` with id `id`: a box with its corners ordered (min <= max), or
// a sphere; no focus (the server's default, the region's centre), no held chunks.
protocol::RegionRequest RequestOf(const RegionArg& region, uint32_t id);

// A point inside the region, for pictures: the focus if set, else the region's centre.
glm::dvec3 InsideOf(const protocol::RegionRequest& request);

// The level-of-detail flags `fetch` and `generate` share: `--lod D1,D2,...` (a cover,
// level i from Di metres of the focus: RegionRequest.lod) and `--focus X,Y,Z` (metres).
// AddLodFlags declares them; ReadLodFlags sets request->lod and request->focus from the
// parsed `args`, failing with the reason for a list that is not comma-separated finite
// numbers (or a focus of other than three). The policy itself is checked by the shared
// rule (region_chunks.h), as the server checks it.
void AddLodFlags(CliArgs* args);
// Only `--lod` (for commands whose focus is their own position: load, record); the list
// read back checked by the shared rule (lod_cover.h CheckLodPolicy), or nullopt if absent.
void AddLodPolicyFlag(CliArgs* args);
Expected<std::optional<std::vector<double>>> ReadLodPolicyFlag(const CliArgs& args);
Status ReadLodFlags(const CliArgs& args, protocol::RegionRequest* request);

}  // namespace cave
