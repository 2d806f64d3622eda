#include "client/replay_command.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "client/chunk_check.h"
#include "client/cli_args.h"
#include "client/load_client.h"
#include "client/move_pattern.h"
#include "client/net/handshake.h"
#include "client/net/stream_client.h"
#include "client/region_arg.h"
#include "client/region_receiver.h"
#include "client/replay_manifest.h"
#include "client/view_region.h"
#include "common/chunk/region.h"
#include "common/noise/prng.h"

namespace cave {
namespace {

namespace p = protocol;
using std::chrono::milliseconds;

// Per connection attempt and per message; a cold region takes seconds, not a minute.
constexpr milliseconds kTimeout{60000};
// Largest region a manifest request may name (the server's default limit).
constexpr uint64_t kMaxRegionChunks = 4096;
constexpr size_t kMaxRecordRequests = 10000;

int Usage(const char* command, const std::string& message) {
  std::fprintf(stderr, "cave-client %s: %s\n", command, message.c_str());
  return 2;
}

int Fail(const char* command, const std::string& message) {
  std::fprintf(stderr, "cave-client %s: %s\n", command, message.c_str());
  return 1;
}

// What the chunks cost on the wire and to decode, over a whole record or replay.
struct WireTally {
  uint64_t mesh_bytes = 0, triangles = 0, canonical_bytes = 0;
  double decode_seconds = 0;
  std::string Line(MeshEncoding encoding) const {
    char line[160];
    std::snprintf(
        line, sizeof line, "  wire: %s, %.2f mesh bytes/triangle, decoded in %.1f ms (%.0f MB/s)\n",
        MeshEncodingName(encoding),
        triangles > 0 ? static_cast<double>(mesh_bytes) / static_cast<double>(triangles) : 0.0,
        1e3 * decode_seconds, DecodeRate(canonical_bytes, decode_seconds));
    return line;
  }
};

// Sends `request` and receives until its RegionComplete. The hashes of the chunks
// received, or the reason there are none (a check failed, a server Error, silence).
Expected<std::map<ChunkKey, uint64_t>> StreamRegion(StreamClient* client, const p::WorldInfo& world,
                                                    const p::RegionRequest& request,
                                                    WireTally* tally) {
  Expected<RegionReceiver> receiver = RegionReceiver::Create(request, world, kMaxRegionChunks);
  if (!receiver) return Unexpected(receiver.error());
  if (Status sent = client->Send(request, kTimeout); !sent) return Unexpected(sent.error());
  std::map<ChunkKey, uint64_t> got;
  // Bounded: each message is a chunk of the region (at most |keys|, then a failure),
  // a Pong or the end; the count guards against a server looping on Pongs.
  for (size_t messages = 0; messages <= receiver->keys().size() + 16; ++messages) {
    const StreamClient::Received r = client->Receive(kTimeout);
    if (r.status != StreamClient::Status::kOk) {
      return Unexpected("receiving: " + r.error);
    }
    RegionReceiver::Outcome o;
    if (const auto* chunk = std::get_if<p::ChunkData>(&r.message)) {
      if (chunk->request_id != request.request_id) {
        return Unexpected("chunk " + chunk->key.ToString() + " for another request");
      }
      ChunkCheckInfo check;
      o = receiver->OnChunk(*chunk, nullptr, &check);
      if (o.event == RegionReceiver::Event::kChunk) {
        got.emplace(chunk->key, chunk->hash);
        tally->mesh_bytes += chunk->mesh.size();
        tally->triangles += check.triangles;
        tally->decode_seconds += check.decode_seconds;
        if (chunk->encoding != MeshEncoding::kRaw) tally->canonical_bytes += check.canonical_bytes;
      }
    } else if (const auto* done = std::get_if<p::RegionComplete>(&r.message)) {
      o = receiver->OnComplete(*done);
      if (o.event == RegionReceiver::Event::kComplete) return got;
      if (o.event == RegionReceiver::Event::kCancelled)
        o.message = "the server cancelled the request";
    } else if (const auto* e = std::get_if<p::Error>(&r.message)) {
      return Unexpected(ServerErrorText(*e));
    } else if (const auto* bye = std::get_if<p::Goodbye>(&r.message)) {
      return Unexpected("the server said goodbye: " + bye->reason);
    } else if (!std::holds_alternative<p::Pong>(r.message)) {
      return Unexpected("unexpected message from the server");
    }
    if (!o.message.empty()) {
      return Unexpected(o.message);
    }
  }
  return Unexpected("more messages than the region has chunks");
}

Expected<p::WorldInfo> Open(StreamClient* client, const std::string& server, const char* command,
                            MeshEncoding encoding) {
  const Expected<HostPort> address = ParseHostPort(server);
  if (!address) return Unexpected(address.error());
  if (Status connected = client->Connect(address->host, address->port, kTimeout); !connected) {
    return Unexpected(connected.error());
  }
  return Handshake(client, std::string("cave-client ") + command, kTimeout, encoding);
}

}  // namespace

int RunRecordCommand(int argc, char** argv, int first) {
  const char* cmd = "record";
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server (required)");
  args.AddValue("manifest", "the manifest file to write (required)");
  args.AddValue("pattern", "how the client moves: walk (default), random or hotspot");
  args.AddValue("seed", "seed of the movement (1)");
  args.AddValue("clients", "number of clients; only 1 is supported (1)");
  args.AddValue("requests", "number of requests to record, 1..10000 (10)");
  args.AddValue("radius", "radius in metres of the region around the client (24)");
  AddLodPolicyFlag(&args);
  args.AddValue("encoding", "mesh encoding to ask for: meshopt (default) or raw");
  args.AddSwitch("help", "show this help");
  if (const Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Usage(cmd, parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client record --server HOST:PORT --manifest FILE [FLAGS]\n%s",
                args.Help().c_str());
    return 0;
  }
  const auto server = args.Value("server");
  const auto path = args.Value("manifest");
  if (!server || !path) return Usage(cmd, "--server HOST:PORT and --manifest FILE are required");
  uint64_t seed = 1;
  int clients = 1, requests = 10;
  double radius = 24;
  for (const Status& read : {Assign(args.GetUint64("seed", seed), &seed),
                             Assign(args.GetInt("clients", clients), &clients),
                             Assign(args.GetInt("requests", requests), &requests),
                             Assign(args.GetDouble("radius", radius), &radius)}) {
    if (!read) return Usage(cmd, read.error());
  }
  if (clients != 1) return Usage(cmd, "only --clients 1 is supported (one ordered sequence)");
  if (requests < 1 || static_cast<size_t>(requests) > kMaxRecordRequests) {
    return Usage(cmd, "--requests must be in 1..10000");
  }
  const Expected<std::optional<std::vector<double>>> lod = ReadLodPolicyFlag(args);
  if (!lod) return Usage(cmd, lod.error());
  // A cover reaches far at little cost (coarse chunks): its radius may be the world's.
  const double max_radius = *lod ? kMaxLodViewRadius : 256;
  if (!(radius > 0 && radius <= max_radius)) {
    return Usage(cmd,
                 "--radius must be in (0, " + std::to_string(static_cast<int>(max_radius)) + "]");
  }
  const std::string pattern_name = args.Value("pattern").value_or("walk");
  const std::optional<MovePatternKind> pattern = ParseMovePattern(pattern_name);
  if (!pattern) return Usage(cmd, "--pattern must be walk, random or hotspot");

  StreamClient client;
  const Expected<MeshEncoding> encoding_flag = args.GetEncoding("encoding", MeshEncoding::kMeshopt);
  if (!encoding_flag) return Usage(cmd, encoding_flag.error());
  const MeshEncoding encoding = *encoding_flag;
  WireTally tally;
  const Expected<p::WorldInfo> world = Open(&client, *server, cmd, encoding);
  if (!world) return Fail(cmd, world.error());
  ReplayManifest m;
  m.world = *world;
  m.world.limits = {};
  m.pattern = pattern_name;
  m.pattern_seed = seed;
  m.radius = radius;
  m.lod = *lod;
  MovePattern mover(*pattern, HashCombine(seed, 0), world->spawn, world->bounds_min,
                    world->bounds_max);
  const double step_s = std::chrono::duration<double>(kLoadStepInterval).count();
  size_t chunks = 0;
  for (int i = 0; i < requests; ++i) {
    const glm::dvec3 pos = i == 0 ? mover.position() : mover.Step(step_s);
    ViewRegion view = MakeViewRegion(*world, pos, radius, static_cast<uint32_t>(i + 1), *lod);
    Expected<std::map<ChunkKey, uint64_t>> got =
        StreamRegion(&client, *world, view.request, &tally);
    if (!got) return Fail(cmd, "request " + std::to_string(i + 1) + ": " + got.error());
    if (got->size() != view.keys.size()) {
      return Fail(cmd, "request " + std::to_string(i + 1) + ": " + std::to_string(got->size()) +
                           " of " + std::to_string(view.keys.size()) + " chunks arrived");
    }
    chunks += got->size();
    m.requests.push_back({view.request, std::move(*got)});
  }
  client.Close();
  std::ofstream f(*path);
  f << ManifestToJson(m);
  if (!f) return Fail(cmd, "cannot write " + *path);
  std::printf("record: %d requests, %zu chunks, world \"%s\" seed %llu generator %u -> %s\n",
              requests, chunks, world->world_name.c_str(),
              static_cast<unsigned long long>(world->seed), world->generator_version,
              path->c_str());
  std::printf("%s", tally.Line(encoding).c_str());
  return 0;
}

int RunReplayCommand(int argc, char** argv, int first) {
  const char* cmd = "replay";
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server or balancer (required)");
  args.AddValue("manifest", "the manifest to replay (required)");
  args.AddValue("encoding", "mesh encoding to ask for: meshopt (default) or raw");
  args.AddSwitch("help", "show this help");
  if (const Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Usage(cmd, parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client replay --server HOST:PORT --manifest FILE\n%s",
                args.Help().c_str());
    return 0;
  }
  const auto server = args.Value("server");
  const auto path = args.Value("manifest");
  if (!server || !path) return Usage(cmd, "--server HOST:PORT and --manifest FILE are required");
  std::ifstream in(*path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) return Usage(cmd, "cannot read " + *path);
  const Expected<ReplayManifest> m = ManifestFromJson(text.str());
  if (!m) return Usage(cmd, *path + ": " + m.error());

  StreamClient client;
  const Expected<MeshEncoding> encoding_flag = args.GetEncoding("encoding", MeshEncoding::kMeshopt);
  if (!encoding_flag) return Usage(cmd, encoding_flag.error());
  const MeshEncoding encoding = *encoding_flag;
  WireTally tally;
  const Expected<p::WorldInfo> world = Open(&client, *server, cmd, encoding);
  if (!world) return Fail(cmd, world.error());
  if (const Status same = CompareWorld(m->world, *world); !same) {
    return Fail(cmd, "another world: " + same.error());
  }
  size_t chunks = 0;
  for (size_t i = 0; i < m->requests.size(); ++i) {
    const std::string where =
        "request " + std::to_string(i + 1) + " of " + std::to_string(m->requests.size());
    p::RegionRequest request = m->requests[i].region;
    request.request_id = static_cast<uint32_t>(i + 1);
    Expected<std::map<ChunkKey, uint64_t>> got = StreamRegion(&client, *world, request, &tally);
    if (!got) return Fail(cmd, where + ": " + got.error());
    if (const Status same = CompareChunks(m->requests[i].chunks, *got); !same) {
      return Fail(cmd, where + ": " + same.error());
    }
    chunks += got->size();
  }
  client.Close();
  std::printf("replay: %zu requests, %zu chunks, all identical to %s\n", m->requests.size(), chunks,
              path->c_str());
  std::printf("%s", tally.Line(encoding).c_str());
  return 0;
}

}  // namespace cave
