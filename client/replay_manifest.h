// A replay manifest (`cave-client record` writes it, `cave-client replay` checks a
// server against it): the world a server announced, the ordered region requests of one
// simulated client, and for each request the hash of every chunk received.
//
// JSON (nlohmann), e.g.
//   {"format": "cave-replay-manifest", "version": 1,
//    "world": {"name", "seed", "generator_version", "voxel_size", "chunk_size",
//              "bounds_min": [x,y,z], "bounds_max": [...], "spawn": [...]},
//    "recorded_with": {"pattern": "walk", "seed": 1, "radius_m": 24},
//    "requests": [{"region": {"kind": "sphere", "centre": [x,y,z], "radius": r}
//                  (or {"kind": "box", "min": [...], "max": [...]}),
//                  "focus": [x,y,z], "lod": [d1, d2, ...] (a level-of-detail cover: optional),
//                  "chunks": {"x,y,z": "%016llx", "x,y,z@level": ..., ...}}, ...]}
// Doubles are written shortest-round-trip, so a request reads back bit-identical.
//
// Thread safety: plain data and pure functions.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/base/expected.h"
#include "common/chunk/chunk_key.h"
#include "common/protocol/messages.h"

namespace cave {

// A manifest with more requests is refused on reading (and never written): replays are
// tests, and 10^5 requests of tens of chunks is already minutes of generation.
inline constexpr size_t kMaxManifestRequests = 100000;

struct ReplayManifest {
  struct Request {
    protocol::RegionRequest region;  // id and held list unused
    std::map<ChunkKey, uint64_t> chunks;
  };
  protocol::WorldInfo world;  // limits unused
  std::string pattern;
  uint64_t pattern_seed = 0;
  double radius = 0;
  std::optional<std::vector<double>> lod;  // recorded with --lod (each request says too)
  std::vector<Request> requests;
};

std::string ManifestToJson(const ReplayManifest& manifest);

// The manifest in `text`, or a reason naming what is missing or malformed.
Expected<ReplayManifest> ManifestFromJson(const std::string& text);

// OkStatus if a server announcing `actual` serves the manifest's world (same generator
// version, seed, voxel and chunk size), else a failure saying what differs.
Status CompareWorld(const protocol::WorldInfo& expected, const protocol::WorldInfo& actual);

// OkStatus if `actual` has exactly the chunks and hashes of `expected`, else a failure
// naming the first difference in key order: "chunk (x, y, z): missing", "... not in the
// manifest", "... hash H, the manifest says E".
Status CompareChunks(const std::map<ChunkKey, uint64_t>& expected,
                     const std::map<ChunkKey, uint64_t>& actual);

}  // namespace cave
