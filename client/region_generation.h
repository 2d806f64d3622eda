// The generating half of `cave-client generate`: every chunk of a list made on a pool of
// threads (each takes the next chunk; the bytes do not depend on who makes which), with
// progress on stderr, and the chunks' statistics summed for --stats.
//
// Thread safety: GenerateRegion starts and joins its own threads; `field` is read by
// all of them (WorldField is safe for concurrent readers).
#pragma once

#include <vector>

#include "common/chunk/chunk_generator.h"
#include "common/chunk/chunk_key.h"
#include "common/chunk/lod_cover.h"
#include "common/world/world_field.h"

namespace cave {

struct GeneratedRegion {
  std::vector<GeneratedChunk> chunks;  // in the order of the keys given
  // From the start until the last worker ran out of chunks (not until it was noticed).
  double seconds = 0;
};

// Generates `chunks` (each for its coarser mask, lod_cover.h; 0 for a plain region) on
// `threads` (>= 1, asserted) threads; `progress`: a line on stderr redrawn every 200 ms.
GeneratedRegion GenerateRegion(const WorldField& field, const std::vector<CoverChunk>& chunks,
                               int threads, bool progress);

// The sums over `chunks` of the figures --stats reports (classification counts, components
// flipped, wall and CPU seconds per phase), and each surface chunk's CPU milliseconds.
struct RegionGenerationStats {
  ChunkStats total;
  std::vector<double> surface_cpu_ms;  // ascending
};
RegionGenerationStats SumGenerationStats(const std::vector<GeneratedChunk>& chunks);

}  // namespace cave
