#include "client/fetch_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "client/fetch_stream.h"
#include "client/net/stream_client.h"
#include "client/region_arg.h"
#include "client/region_output.h"
#include "client/region_receiver.h"

namespace cave {
namespace {

namespace p = protocol;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// As for `generate`: far more than one would fetch at once, far less than would exhaust
// memory (a chunk mesh is tens of kilobytes). The server's own limit is usually lower.
constexpr uint64_t kMaxChunks = 50000;
constexpr uint32_t kRequestId = 1;

int Usage(const std::string& message) {
  std::fprintf(stderr, "cave-client fetch: %s\n", message.c_str());
  return 2;
}

int Failure(const std::string& message) {
  std::fprintf(stderr, "cave-client fetch: %s\n", message.c_str());
  return 1;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct FetchOptions {
  p::RegionRequest request;
  std::string server;  // as given, HOST:PORT
  std::string host;
  uint16_t port = 0;
  milliseconds timeout{30000};
  bool quiet = false;
  MeshEncoding encoding = MeshEncoding::kMeshopt;
  RegionOutputPaths outputs;
};

// The options of argv[first..argc), or std::nullopt when --help was asked for (and
// printed); fails with the reason for bad arguments.
Expected<std::optional<FetchOptions>> ParseOptions(int argc, char** argv, int first) {
  Expected<RegionArgs> split = SplitRegionArg(argc, argv, first, /*allow_sphere=*/true);
  if (!split) return Unexpected(split.error());
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server (required)");
  AddOutputFlags(&args, "write statistics and the chunk hashes as JSON");
  args.AddValue("timeout", "seconds to wait for the connection and for each message (30)");
  args.AddValue("encoding", "mesh encoding to ask for: meshopt (default) or raw");
  AddLodFlags(&args);
  args.AddSwitch("quiet", "print nothing but errors");
  args.AddSwitch("help", "show this help");
  if (Status parsed = args.Parse(static_cast<int>(split->rest.size()), split->rest.data(), 1);
      !parsed) {
    return Unexpected(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf(
        "usage: cave-client fetch --server HOST:PORT (--box X0 Y0 Z0 X1 Y1 Z1 | --sphere X Y Z "
        "R) [FLAGS]\n"
        "  --box X0 Y0 Z0 X1 Y1 Z1   world box in metres: every chunk meeting it\n"
        "  --sphere X Y Z R          centre and radius in metres: every chunk within R\n%s",
        args.Help().c_str());
    return std::optional<FetchOptions>();
  }
  if (!split->region) return Unexpected("--box X0 Y0 Z0 X1 Y1 Z1 or --sphere X Y Z R is required");
  FetchOptions o;
  o.request = RequestOf(*split->region, kRequestId);
  const auto server = args.Value("server");
  if (!server) return Unexpected("--server HOST:PORT is required");
  o.server = *server;
  const Expected<HostPort> address = ParseHostPort(*server);
  if (!address) return Unexpected(address.error());
  o.host = address->host;
  o.port = address->port;
  const Expected<double> timeout = args.GetDouble("timeout", 30);
  if (!timeout) return Unexpected(timeout.error());
  const double timeout_s = *timeout;
  if (!(timeout_s > 0 && timeout_s <= 86400)) return Unexpected("--timeout must be in (0, 86400]");
  o.timeout = milliseconds{static_cast<int64_t>(std::ceil(timeout_s * 1000))};
  o.quiet = args.Has("quiet");
  const Expected<MeshEncoding> encoding = args.GetEncoding("encoding", MeshEncoding::kMeshopt);
  if (!encoding) return Unexpected(encoding.error());
  o.encoding = *encoding;
  Expected<RegionOutputPaths> outputs = OutputPathsOf(args);
  if (!outputs) return Unexpected(outputs.error());
  o.outputs = std::move(*outputs);
  if (Status lod = ReadLodFlags(args, &o.request); !lod) return Unexpected(lod.error());
  return std::optional<FetchOptions>(std::move(o));
}

// The --stats figures of the stream (the region's own are AddRegionStats').
nlohmann::ordered_json StreamStats(const FetchOptions& o, const FetchStream& fetch,
                                   const StreamClient& client, size_t chunks_expected,
                                   double per_triangle, bool ok, double seconds) {
  const p::WorldInfo& info = fetch.info();
  nlohmann::ordered_json j;
  j["ok"] = ok;
  j["server"] = o.server;
  j["world"] = info.world_name;
  j["seed"] = info.seed;
  j["generator_version"] = info.generator_version;
  j["protocol_version"] = info.protocol_version;
  j["chunks"] = fetch.received();
  j["chunks_expected"] = chunks_expected;
  j["bytes"] = fetch.mesh_bytes();
  j["wire_bytes"] = client.bytes_received();
  j["bytes_per_triangle"] = per_triangle;
  j["encoding"] = fetch.encodings();
  j["decode_seconds"] = fetch.decode_seconds();
  j["decode_mb_per_s"] = DecodeRate(fetch.canonical_bytes(), fetch.decode_seconds());
  j["raw_float_bytes"] = fetch.float_bytes();
  j["seconds"] = seconds;
  j["seconds_to_first_chunk"] = fetch.seconds_to_first_chunk();
  j["hash_failures"] = fetch.hash_failures();
  j["errors"] = fetch.errors();
  if (o.request.lod) j["lod"] = *o.request.lod;
  return j;
}

}  // namespace

int RunFetchCommand(int argc, char** argv, int first) {
  Expected<std::optional<FetchOptions>> parsed = ParseOptions(argc, argv, first);
  if (!parsed) return Usage(parsed.error());
  if (!*parsed) return 0;  // --help
  const FetchOptions& o = **parsed;

  const auto start = Clock::now();
  StreamClient client;
  if (Status connected = client.Connect(o.host, o.port, o.timeout); !connected) {
    return Failure(connected.error());
  }
  FetchStream fetch(&client, o.quiet, o.timeout, o.encoding);
  if (!fetch.Handshake()) return 1;
  const p::WorldInfo& info = fetch.info();
  if (!o.quiet) {
    std::printf("fetch: %s: world \"%s\", seed %llu, generator %u, protocol %u\n", o.server.c_str(),
                info.world_name.c_str(), static_cast<unsigned long long>(info.seed),
                info.generator_version, info.protocol_version);
    std::fflush(stdout);
  }

  // The chunk set by the server's own rule, bounded before anything is listed (a
  // mistyped radius must not exhaust memory); the server's limit, in WorldInfo, is
  // usually lower and it says so.
  Expected<RegionReceiver> receiver = RegionReceiver::Create(o.request, info, kMaxChunks);
  if (!receiver) return Failure(receiver.error());
  std::vector<ChunkKey> keys = receiver->keys();
  std::sort(keys.begin(), keys.end());
  const bool streamed = fetch.Stream(o.request, &*receiver);
  client.Close();
  // Chunks per level of what arrived (a plain region: all level 0).
  std::map<int, uint64_t> levels;
  for (const ChunkKey& k : keys) {
    if (fetch.mesh(k) != nullptr) ++levels[k.level];
  }
  const double stream_seconds = SecondsSince(start);
  fetch.EndProgress();

  std::vector<RegionChunk> chunks;
  for (const ChunkKey& k : keys) {
    if (const ChunkMesh* m = fetch.mesh(k)) chunks.push_back({m, fetch.data(k)->hash});
  }
  const AssembledRegion region = AssembleRegion(chunks, info.voxel_size);
  const size_t triangles = region.welded.mesh.triangles.size();
  const double per_triangle =
      triangles > 0 ? static_cast<double>(fetch.mesh_bytes()) / triangles : 0.0;
  const double seconds = SecondsSince(start);
  const bool ok = streamed && region.report.seamless();
  if (!o.quiet) {
    std::printf(
        "fetch: %zu chunks (%llu with surface), %zu triangles, %.3f MB of mesh "
        "(%.2f bytes/triangle; raw float buffers %.2f), %.2f s (first chunk after %.3f s)\n"
        "  wire: %s, decoded in %.1f ms (%.0f MB/s of canonical bytes)\n  %s\n",
        fetch.received(), static_cast<unsigned long long>(region.chunks_with_surface), triangles,
        static_cast<double>(fetch.mesh_bytes()) / 1e6, per_triangle,
        triangles > 0 ? static_cast<double>(fetch.float_bytes()) / triangles : 0.0, stream_seconds,
        fetch.seconds_to_first_chunk(), fetch.encodings().c_str(), 1e3 * fetch.decode_seconds(),
        DecodeRate(fetch.canonical_bytes(), fetch.decode_seconds()),
        ValidationSummary(region.report, streamed).c_str());
    if (o.request.lod) {
      std::string text;
      for (const auto& [level, n] : levels) {
        text +=
            (text.empty() ? "" : ", ") + std::to_string(n) + " of level " + std::to_string(level);
      }
      std::printf("  levels: %s\n", text.empty() ? "none" : text.c_str());
    }
  }
  int status = ok ? 0 : 1;
  // A mesh and picture only of a complete region: a partial one would pass for a result.
  if (streamed) {
    if (Status written = WriteRegionFiles(region, o.outputs, InsideOf(o.request)); !written) {
      status = Failure(written.error());
    }
  }
  if (o.outputs.stats) {
    nlohmann::ordered_json j =
        StreamStats(o, fetch, client, keys.size(), per_triangle, ok, seconds);
    AddRegionStats(region, &j);
    nlohmann::ordered_json per_level = nlohmann::ordered_json::object();
    for (const auto& [level, n] : levels) per_level[std::to_string(level)] = n;
    j["levels"] = per_level;
    if (Status written = WriteJsonFile(*o.outputs.stats, j); !written)
      status = Failure(written.error());
  }
  return status;
}

}  // namespace cave
