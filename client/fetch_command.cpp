#include "client/fetch_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>
#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "client/net/handshake.h"
#include "client/net/stream_client.h"
#include "client/region_receiver.h"
#include "client/render/mesh_renderer.h"
#include "client/render/png_writer.h"
#include "common/chunk/chunk_encoding.h"
#include "common/chunk/chunk_weld.h"
#include "common/chunk/region.h"
#include "common/mesh/mesh_writer.h"

namespace cave {
namespace {

namespace p = protocol;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// As for `generate`: far more than one would fetch at once, far less than would exhaust
// memory (a chunk mesh is tens of kilobytes). The server's own limit is usually lower.
constexpr uint64_t kMaxChunks = 50000;
constexpr uint32_t kRequestId = 1;
// Progress on stderr is redrawn this often (the wait for a message is sliced by it).
constexpr milliseconds kProgressInterval{200};
// Errors listed on stderr; all of them are counted and written to --stats.
constexpr size_t kMaxErrorsPrinted = 20;

int Usage(const std::string& message) {
  std::fprintf(stderr, "cave-client fetch: %s\n", message.c_str());
  return 2;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string HashHex(uint64_t hash) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

std::string KeyName(const ChunkKey& k) {
  return std::to_string(k.x) + "," + std::to_string(k.y) + "," + std::to_string(k.z);
}

// The region from the command line: --box or --sphere with their numbers.
struct RegionArg {
  p::RegionRequest::Kind kind = p::RegionRequest::Kind::kBox;
  double v[6] = {0, 0, 0, 0, 0, 0};  // box: X0 Y0 Z0 X1 Y1 Z1; sphere: X Y Z R
};

// Takes `count` finite numbers after argv[*i] (a flag), advancing *i past them.
bool TakeNumbers(int argc, char** argv, int* i, int count, double* out, std::string* error) {
  const std::string flag = argv[*i];
  if (*i + count >= argc) {
    *error = flag + " needs " + std::to_string(count) + " numbers";
    return false;
  }
  for (int k = 0; k < count; ++k) {
    const char* text = argv[*i + 1 + k];
    char* end = nullptr;
    out[k] = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(out[k])) {
      *error = flag + " expects finite numbers, got '" + text + "'";
      return false;
    }
  }
  *i += count;
  return true;
}

// Everything learned while streaming one region.
class Fetch {
 public:
  Fetch(StreamClient* client, bool quiet, milliseconds timeout)
      : client_(client), quiet_(quiet), timeout_(timeout) {}

  void Fail(const std::string& error) {
    if (errors_.size() < kMaxErrorsPrinted) {
      std::fprintf(stderr, "%scave-client fetch: %s\n", progress_shown_ ? "\n" : "", error.c_str());
      progress_shown_ = false;
    }
    errors_.push_back(error);
  }

  // Hello and WorldInfo. False (with the reason recorded) if the server refuses or
  // speaks another protocol version.
  bool Handshake() {
    Expected<p::WorldInfo> info =
        cave::Handshake(client_, "cave-client fetch", timeout_, encoding_);
    if (!info) {
      Fail(info.error());
      return false;
    }
    info_ = *info;
    return true;
  }

  // Sends the request and receives until RegionComplete (or a failure), every message
  // judged by `receiver` (made for `request`; it must outlive the call).
  bool Stream(const p::RegionRequest& request, RegionReceiver* receiver) {
    receiver_ = receiver;
    expected_ = receiver->keys().size();
    start_ = Clock::now();
    if (Status sent = client_->Send(request, timeout_); !sent) {
      Fail(sent.error());
      return false;
    }
    last_send_ = last_message_ = last_progress_ = Clock::now();
    // Keep-alive: a server with an idle timeout hears from us well within it even while
    // a large cold region keeps it busy.
    const uint32_t idle_ms = info_.limits.idle_timeout_ms;
    const milliseconds ping_every{idle_ms > 0 ? std::max<uint32_t>(idle_ms / 3, 1) : 0};
    uint64_t nonce = 0;
    for (;;) {
      const StreamClient::Received r = client_->Receive(kProgressInterval);
      const auto now = Clock::now();
      if (now - last_progress_ >= kProgressInterval) ShowProgress();
      if (r.status == StreamClient::Status::kTimeout) {
        if (now - last_message_ >= timeout_) {
          Fail("timed out: no message from the server for " +
               std::to_string(timeout_.count() / 1000.0) + " s");
          return false;
        }
        if (ping_every.count() > 0 && now - last_send_ >= ping_every) {
          if (Status sent = client_->Send(p::Ping{++nonce}, timeout_); !sent) {
            Fail(sent.error());
            return false;
          }
          last_send_ = now;
        }
        continue;
      }
      if (r.status != StreamClient::Status::kOk) {
        Fail("receiving: " + r.error);
        return false;
      }
      last_message_ = now;
      if (const auto* chunk = std::get_if<p::ChunkData>(&r.message)) {
        OnChunk(*chunk);
      } else if (const auto* done = std::get_if<p::RegionComplete>(&r.message)) {
        ShowProgress();
        return OnComplete(*done);
      } else if (const auto* e = std::get_if<p::Error>(&r.message)) {
        Fail(ServerErrorText(*e));
        return false;
      } else if (const auto* bye = std::get_if<p::Goodbye>(&r.message)) {
        Fail("the server said goodbye: " + bye->reason);
        return false;
      } else if (!std::holds_alternative<p::Pong>(r.message)) {
        Fail("unexpected message from the server while streaming");
        return false;
      }
    }
  }

  // Ends the progress line, if one is showing.
  void EndProgress() {
    if (progress_shown_) std::fprintf(stderr, "\n");
    progress_shown_ = false;
  }

  const p::WorldInfo& info() const { return info_; }
  const std::vector<std::string>& errors() const { return errors_; }
  uint64_t hash_failures() const { return hash_failures_; }
  uint64_t mesh_bytes() const { return mesh_bytes_; }
  // Canonical bytes decoded from another encoding than raw.
  uint64_t canonical_bytes() const { return canonical_bytes_; }
  double decode_seconds() const { return decode_seconds_; }
  // The chunks' encodings, comma-separated ("meshopt"; "raw" from an older server).
  std::string encodings() const {
    std::string out;
    for (const std::string& e : encodings_) out += (out.empty() ? "" : ",") + e;
    return out;
  }
  void set_encoding(MeshEncoding e) { encoding_ = e; }
  uint64_t float_bytes() const { return float_bytes_; }
  size_t received() const { return received_; }
  double seconds_to_first_chunk() const { return first_chunk_seconds_; }
  // The received chunk of `key`, or nullptr.
  const p::ChunkData* data(const ChunkKey& key) const {
    const auto it = slots_.find(key);
    return it != slots_.end() ? &it->second.data : nullptr;
  }
  const ChunkMesh* mesh(const ChunkKey& key) const {
    const auto it = slots_.find(key);
    return it != slots_.end() ? &it->second.mesh : nullptr;
  }

 private:
  struct Received {
    p::ChunkData data;
    ChunkMesh mesh;
  };

  void OnChunk(const p::ChunkData& chunk) {
    if (received_ == 0) first_chunk_seconds_ = SecondsSince(start_);
    if (chunk.request_id != receiver_->request_id()) {
      Fail("chunk " + chunk.key.ToString() + " for unknown request " +
           std::to_string(chunk.request_id));
      return;
    }
    ChunkMesh decoded;
    ChunkCheckInfo check;
    const RegionReceiver::Outcome o = receiver_->OnChunk(chunk, &decoded, &check);
    received_ = receiver_->received();
    if (o.event == RegionReceiver::Event::kChunk || o.event == RegionReceiver::Event::kBadChunk) {
      mesh_bytes_ += chunk.mesh.size();
      decode_seconds_ += check.decode_seconds;
      if (chunk.encoding != MeshEncoding::kRaw) canonical_bytes_ += check.canonical_bytes;
      encodings_.insert(MeshEncodingName(chunk.encoding));
    }
    if (o.event != RegionReceiver::Event::kChunk) {
      if (o.kind == "hash") ++hash_failures_;
      Fail(o.message);
      return;
    }
    // Raw float buffers for comparison: float3 position + float3 normal per vertex,
    // three u32 indices per triangle.
    float_bytes_ += decoded.positions.size() * 24 + decoded.triangles.size() * 12;
    slots_.insert_or_assign(chunk.key, Received{chunk, std::move(decoded)});
  }

  bool OnComplete(const p::RegionComplete& done) {
    if (done.request_id != receiver_->request_id()) {
      Fail("RegionComplete for unknown request " + std::to_string(done.request_id));
      return false;
    }
    const RegionReceiver::Outcome o = receiver_->OnComplete(done);
    if (o.event == RegionReceiver::Event::kCancelled) Fail("the server cancelled the request");
    if (o.event == RegionReceiver::Event::kMismatch) Fail(o.message);
    const std::vector<ChunkKey> missing = receiver_->Missing();
    for (size_t i = 0; i < missing.size() && i < 3; ++i) {
      Fail("chunk " + missing[i].ToString() + " is missing or failed its checks");
    }
    if (missing.size() > 3)
      Fail(std::to_string(missing.size()) + " chunks missing or failed in all");
    return errors_.empty();
  }

  void ShowProgress() {
    last_progress_ = Clock::now();
    if (quiet_) return;
    std::fprintf(stderr, "\rfetching: %zu / %zu chunks, %.2f MB, %.1f s", received_, expected_,
                 static_cast<double>(mesh_bytes_) / 1e6, SecondsSince(start_));
    progress_shown_ = true;
  }

  StreamClient* client_;
  bool quiet_;
  milliseconds timeout_;
  p::WorldInfo info_;
  MeshEncoding encoding_ = MeshEncoding::kMeshopt;  // asked for in the Hello
  RegionReceiver* receiver_ = nullptr;
  std::map<ChunkKey, Received> slots_;  // the chunks that passed
  size_t expected_ = 0, received_ = 0;
  uint64_t hash_failures_ = 0, mesh_bytes_ = 0, float_bytes_ = 0, canonical_bytes_ = 0;
  double decode_seconds_ = 0;        // wire encoding to canonical bytes, in total
  std::set<std::string> encodings_;  // the encodings the chunks came in
  double first_chunk_seconds_ = 0;
  std::vector<std::string> errors_;
  bool progress_shown_ = false;
  Clock::time_point start_, last_send_, last_message_, last_progress_;
};

}  // namespace

int RunFetchCommand(int argc, char** argv, int first) {
  // --box and --sphere take several numbers: collect them before the flag parser.
  std::vector<char*> rest{argv[0]};
  std::optional<RegionArg> region;
  std::string error;
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--box" || arg == "--sphere") {
      if (region) return Usage("give one --box or one --sphere");
      RegionArg r;
      r.kind = arg == "--box" ? p::RegionRequest::Kind::kBox : p::RegionRequest::Kind::kSphere;
      if (!TakeNumbers(argc, argv, &i, arg == "--box" ? 6 : 4, r.v, &error)) return Usage(error);
      region = r;
      continue;
    }
    rest.push_back(argv[i]);
  }
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server (required)");
  args.AddValue("out", "write the welded mesh: PLY, or OBJ if FILE ends in .obj");
  args.AddValue("png", "render the welded region to a PNG file");
  args.AddValue("stats", "write statistics and the chunk hashes as JSON");
  args.AddValue("timeout", "seconds to wait for the connection and for each message (30)");
  args.AddValue("encoding", "mesh encoding to ask for: meshopt (default) or raw");
  args.AddSwitch("quiet", "print nothing but errors");
  args.AddSwitch("help", "show this help");
  if (const Status parsed = args.Parse(static_cast<int>(rest.size()), rest.data(), 1); !parsed) {
    return Usage(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf(
        "usage: cave-client fetch --server HOST:PORT (--box X0 Y0 Z0 X1 Y1 Z1 | --sphere X Y Z "
        "R) [FLAGS]\n"
        "  --box X0 Y0 Z0 X1 Y1 Z1   world box in metres: every chunk meeting it\n"
        "  --sphere X Y Z R          centre and radius in metres: every chunk within R\n%s",
        args.Help().c_str());
    return 0;
  }
  if (!region) return Usage("--box X0 Y0 Z0 X1 Y1 Z1 or --sphere X Y Z R is required");
  if (region->kind == p::RegionRequest::Kind::kSphere && !(region->v[3] > 0)) {
    return Usage("--sphere needs a positive radius");
  }
  const auto server = args.Value("server");
  if (!server) return Usage("--server HOST:PORT is required");
  const Expected<HostPort> address = ParseHostPort(*server);
  if (!address) return Usage(address.error());
  const Expected<double> timeout_flag = args.GetDouble("timeout", 30);
  if (!timeout_flag) return Usage(timeout_flag.error());
  const double timeout_s = *timeout_flag;
  if (!(timeout_s > 0 && timeout_s <= 86400)) return Usage("--timeout must be in (0, 86400]");
  const milliseconds timeout{static_cast<int64_t>(std::ceil(timeout_s * 1000))};
  const bool quiet = args.Has("quiet");
  const Expected<MeshEncoding> encoding_flag = args.GetEncoding("encoding", MeshEncoding::kMeshopt);
  if (!encoding_flag) return Usage(encoding_flag.error());
  const MeshEncoding encoding = *encoding_flag;

  const auto start = Clock::now();
  StreamClient client;
  if (const Status connected = client.Connect(address->host, address->port, timeout); !connected) {
    std::fprintf(stderr, "cave-client fetch: %s\n", connected.error().c_str());
    return 1;
  }
  Fetch fetch(&client, quiet, timeout);
  fetch.set_encoding(encoding);
  if (!fetch.Handshake()) return 1;
  const p::WorldInfo& info = fetch.info();
  if (!quiet) {
    std::printf("fetch: %s: world \"%s\", seed %llu, generator %u, protocol %u\n", server->c_str(),
                info.world_name.c_str(), static_cast<unsigned long long>(info.seed),
                info.generator_version, info.protocol_version);
    std::fflush(stdout);
  }

  // The request and the chunk set it must produce.
  p::RegionRequest request;
  request.request_id = kRequestId;
  request.kind = region->kind;
  const double* v = region->v;
  glm::dvec3 lo, hi;
  if (region->kind == p::RegionRequest::Kind::kBox) {
    // Corners in any order, as `generate` takes them.
    lo = glm::min(glm::dvec3(v[0], v[1], v[2]), glm::dvec3(v[3], v[4], v[5]));
    hi = glm::max(glm::dvec3(v[0], v[1], v[2]), glm::dvec3(v[3], v[4], v[5]));
    request.box_min = lo;
    request.box_max = hi;
  } else {
    request.centre = {v[0], v[1], v[2]};
    request.radius = v[3];
    lo = request.centre - v[3];
    hi = request.centre + v[3];
  }
  // The chunk set by the server's own rule, bounded before anything is listed (a
  // mistyped radius must not exhaust memory); the server's limit, in WorldInfo, is
  // usually lower and it says so.
  Expected<RegionReceiver> receiver = RegionReceiver::Create(request, info, kMaxChunks);
  if (!receiver) {
    std::fprintf(stderr, "cave-client fetch: %s\n", receiver.error().c_str());
    return 1;
  }
  std::vector<ChunkKey> keys = receiver->keys();
  std::sort(keys.begin(), keys.end());
  const bool streamed = fetch.Stream(request, &*receiver);
  client.Close();
  const double stream_seconds = SecondsSince(start);
  fetch.EndProgress();

  // Weld and validate in the region's canonical order (as `generate` does), so the
  // mesh is the same whatever order the chunks arrived in.
  std::vector<const ChunkMesh*> meshes;
  uint64_t non_empty = 0;
  nlohmann::ordered_json hashes = nlohmann::ordered_json::object();
  for (const ChunkKey& k : keys) {
    const ChunkMesh* m = fetch.mesh(k);
    if (!m) continue;
    meshes.push_back(m);
    non_empty += !m->empty();
    hashes[KeyName(k)] = HashHex(fetch.data(k)->hash);
  }
  const RegionReport report = ValidateRegion(meshes, info.voxel_size);
  const WeldedRegion welded = WeldChunks(meshes, info.voxel_size);
  const size_t triangles = welded.mesh.triangles.size();
  const double per_triangle =
      triangles > 0 ? static_cast<double>(fetch.mesh_bytes()) / triangles : 0.0;
  const double seconds = SecondsSince(start);
  const bool ok = streamed && report.seamless();
  if (!quiet) {
    std::printf(
        "fetch: %zu chunks (%llu with surface), %zu triangles, %.3f MB of mesh "
        "(%.2f bytes/triangle; raw float buffers %.2f), %.2f s (first chunk after %.3f s)\n"
        "  wire: %s, decoded in %.1f ms (%.0f MB/s of canonical bytes)\n"
        "  validation: %s (interior open edges %zu, outer open edges %zu, non-manifold edges "
        "%zu)\n",
        fetch.received(), static_cast<unsigned long long>(non_empty), triangles,
        static_cast<double>(fetch.mesh_bytes()) / 1e6, per_triangle,
        triangles > 0 ? static_cast<double>(fetch.float_bytes()) / triangles : 0.0, stream_seconds,
        fetch.seconds_to_first_chunk(), fetch.encodings().c_str(), 1e3 * fetch.decode_seconds(),
        DecodeRate(fetch.canonical_bytes(), fetch.decode_seconds()),
        !streamed           ? "INCOMPLETE"
        : report.seamless() ? "seamless"
                            : "BROKEN SEAMS",
        report.interior_open_edges, report.outer_open_edges, report.mesh.nonmanifold_edges);
  }
  int status = ok ? 0 : 1;
  // A mesh and picture only of a complete region: a partial one would pass for a result.
  if (auto out = args.Value("out"); out && streamed) {
    if (const Status written = WriteMesh(welded.mesh, *out); !written) {
      std::fprintf(stderr, "cave-client fetch: %s\n", written.error().c_str());
      status = 1;
    }
  }
  if (auto png = args.Value("png"); png && streamed) {
    const glm::dvec3 inside = request.focus.value_or(0.5 * (lo + hi));
    if (const Status written =
            WritePng(RenderMesh(welded.mesh, RegionViewOptions(welded.mesh, inside)), *png);
        !written) {
      std::fprintf(stderr, "cave-client fetch: %s\n", written.error().c_str());
      status = 1;
    }
  }
  if (auto path = args.Value("stats")) {
    nlohmann::ordered_json j;
    j["ok"] = ok;
    j["server"] = *server;
    j["world"] = info.world_name;
    j["seed"] = info.seed;
    j["generator_version"] = info.generator_version;
    j["protocol_version"] = info.protocol_version;
    j["chunks"] = fetch.received();
    j["chunks_expected"] = keys.size();
    j["chunks_with_surface"] = non_empty;
    j["triangles"] = triangles;
    j["vertices"] = welded.mesh.positions.size();
    j["bytes"] = fetch.mesh_bytes();
    j["wire_bytes"] = client.bytes_received();
    j["bytes_per_triangle"] = per_triangle;
    j["encoding"] = fetch.encodings();
    j["decode_seconds"] = fetch.decode_seconds();
    j["decode_mb_per_s"] = DecodeRate(fetch.canonical_bytes(), fetch.decode_seconds());
    j["raw_float_bytes"] = fetch.float_bytes();
    j["seconds"] = seconds;
    j["seconds_to_first_chunk"] = fetch.seconds_to_first_chunk();
    j["seamless"] = report.seamless();
    j["interior_open_edges"] = report.interior_open_edges;
    j["outer_open_edges"] = report.outer_open_edges;
    j["nonmanifold_edges"] = report.mesh.nonmanifold_edges;
    j["hash_failures"] = fetch.hash_failures();
    j["errors"] = fetch.errors();
    j["chunk_hashes"] = hashes;
    std::ofstream f(*path);
    f << j.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "cave-client fetch: cannot write %s\n", path->c_str());
      status = 1;
    }
  }
  return status;
}

}  // namespace cave
