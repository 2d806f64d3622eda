// One simulated game client of `cave-client load`: connects and says Hello, starts at
// the world's spawn and moves (MovePattern) one step every kLoadStepInterval; when a
// step changes the chunk set of its view region (view_region.h) it asks for the new
// region with the chunks it already holds in the held list (so the server skips them)
// and cancels the previous request if that is still open. Region latency is therefore
// measured on the requests that completed: under overload, requests slower than the
// walk are cancelled (counted) rather than measured. Every chunk and RegionComplete is
// checked by the request's RegionReceiver; how each request ended is counted exactly
// once by LoadRequests (load_requests.h). A dropped connection (closed, error,
// Goodbye, silence) is re-opened with bounded exponential backoff, counted as a
// reconnect.
//
// Counters shared by all clients are atomics (read by the progress line); latencies
// and errors by kind are the client's own and read after Run returns.
//
// Thread safety: a LoadClient runs on one thread; LoadCounters may be read anywhere.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "client/move_pattern.h"
#include "common/chunk/chunk_codec.h"

namespace cave {

// Twice a second: a moving player's view changes by a metre or two per step.
inline constexpr std::chrono::milliseconds kLoadStepInterval{500};

struct LoadCounters {
  std::atomic<uint64_t> connected{0};  // connections open now
  // How requests ended (load_requests.h): requests = completed + cancelled + failed +
  // abandoned + those open now. `cancels` counts the Cancel messages sent.
  std::atomic<uint64_t> requests{0}, completed{0}, cancelled{0}, failed{0}, abandoned{0};
  std::atomic<uint64_t> cancels{0};
  std::atomic<uint64_t> chunks{0}, chunks_skipped{0}, mesh_bytes{0}, wire_bytes{0};
  // Of the chunks received: triangles, and canonical bytes decoded from a compressed
  // encoding in decode_ns nanoseconds.
  std::atomic<uint64_t> triangles{0}, canonical_bytes{0}, decode_ns{0};
  std::atomic<uint64_t> errors{0}, validation_failures{0}, reconnects{0};
};

struct LoadClientOptions {
  std::string host;
  uint16_t port = 0;
  MovePatternKind pattern = MovePatternKind::kWalk;
  uint64_t seed = 1;  // this client's own (already combined with its index)
  double radius = 24;
  // Level-of-detail view regions (the cover of the sphere, level i from lod[i - 1] metres
  // of the client): re-requested as the client moves, with its held (key, mask) set.
  std::optional<std::vector<double>> lod;
  MeshEncoding encoding = MeshEncoding::kMeshopt;         // asked for in the Hello
  std::chrono::steady_clock::time_point start, deadline;  // of the whole run
};

// A latency sample: when the request was sent (seconds since the run's start) and how
// long it took (milliseconds).
struct LatencySample {
  double at_s = 0, ms = 0;
};

struct LoadClientResult {
  std::vector<LatencySample> first_chunk, region;  // region: non-cancelled completions
  std::map<std::string, uint64_t> errors;          // by kind (validation kinds included)
  bool connected_at_end = false;
  bool ever_connected = false;
  std::vector<std::string> first_messages;  // the first few error texts, for the report
};

class LoadClient {
 public:
  LoadClient(const LoadClientOptions& options, LoadCounters* counters)
      : options_(options), counters_(counters) {}

  // Runs until options.deadline (plus at most one receive slice) and returns what it saw.
  LoadClientResult Run();

 private:
  LoadClientOptions options_;
  LoadCounters* counters_;
};

}  // namespace cave
