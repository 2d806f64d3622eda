#include "client/load_client.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <set>
#include <thread>
#include <variant>

#include "client/load_requests.h"
#include "client/net/handshake.h"
#include "client/net/stream_client.h"
#include "client/region_receiver.h"
#include "client/view_region.h"
#include "common/chunk/region.h"

namespace cave {
namespace {

namespace p = protocol;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr milliseconds kConnectTimeout{5000};
// An open request with no message for this long counts as a dead connection.
constexpr milliseconds kSilenceTimeout{30000};
// The longest wait for a message: the client must notice its step and the deadline.
constexpr milliseconds kReceiveSlice{100};
// Reconnect backoff: 100 ms doubling to 2 s, each wait jittered to 75..125 % so clients
// dropped together do not return together.
constexpr milliseconds kBackoffFirst{100}, kBackoffMax{2000};
// Error texts kept per client for the report (all are counted).
constexpr size_t kMaxMessagesKept = 3;
// Held chunks farther than this many chunk widths beyond the view radius are forgotten
// (a game client unloads what is behind it), which also bounds the held list.
constexpr double kHeldKeepChunks = 2.0;

// A held entry is at most kHeldEntryBytes on the wire (key of three varints, fixed64
// hash, tags and lengths: about 20); kRequestBytes covers the rest of the request.
constexpr size_t kHeldEntryBytes = 32, kRequestBytes = 256;

size_t HeldListCap(const p::ServerLimits& limits) {
  size_t cap = limits.max_chunks_per_request > 0 ? limits.max_chunks_per_request : SIZE_MAX;
  if (limits.max_frame_bytes > kRequestBytes) {
    cap = std::min<size_t>(cap, (limits.max_frame_bytes - kRequestBytes) / kHeldEntryBytes);
  }
  return cap;
}

double Ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

class Session {
 public:
  Session(const LoadClientOptions& o, LoadCounters* c, LoadClientResult* r) : o_(o), c_(c), r_(r) {}

  void Run() {
    milliseconds backoff = kBackoffFirst;
    Prng jitter(HashCombine(o_.seed, 0x6a177e5));
    bool first = true;
    while (Clock::now() < o_.deadline) {
      if (!first) {
        ++c_->reconnects;
        const auto wait =
            milliseconds(static_cast<int64_t>(backoff.count() * (0.75 + 0.5 * jitter.Uniform01())));
        std::this_thread::sleep_until(std::min(o_.deadline, Clock::now() + wait));
        backoff = std::min(kBackoffMax, backoff * 2);
        if (Clock::now() >= o_.deadline) break;
      }
      first = false;
      if (!Open()) continue;
      backoff = kBackoffFirst;
      Stream();
      requests_.Abandon();
      SyncTally();
      if (client_.connected()) {
        r_->connected_at_end = true;
        client_.Close();
        --c_->connected;
        break;
      }
      --c_->connected;
    }
  }

 private:
  void Error(const std::string& kind, const std::string& message, bool validation = false) {
    ++r_->errors[kind];
    ++c_->errors;
    if (validation) ++c_->validation_failures;
    if (r_->first_messages.size() < kMaxMessagesKept) r_->first_messages.push_back(message);
  }

  bool Open() {
    if (const Status connected = client_.Connect(o_.host, o_.port, kConnectTimeout); !connected) {
      Error("connect", connected.error());
      return false;
    }
    Expected<p::WorldInfo> info =
        Handshake(&client_, "cave-client load", kConnectTimeout, o_.encoding);
    AccountBytes();
    if (!info) {
      Error("handshake", info.error());
      client_.Close();
      return false;
    }
    // A different world (another replica with another spec) invalidates what is held.
    if (world_ &&
        (world_->seed != info->seed || world_->generator_version != info->generator_version)) {
      held_.clear();
    }
    if (!mover_) {
      mover_.emplace(o_.pattern, o_.seed, info->spawn, info->bounds_min, info->bounds_max);
    }
    world_ = *info;
    requests_ = LoadRequests();
    synced_ = LoadTally{};
    last_keys_.clear();
    r_->ever_connected = true;
    ++c_->connected;
    return true;
  }

  void AccountBytes() {
    const uint64_t total = client_.bytes_received();
    c_->wire_bytes += total - bytes_seen_;
    bytes_seen_ = total;
  }

  // Until the deadline or a dropped connection (then closed, with the reason counted).
  void Stream() {
    auto next_step = Clock::now();
    auto last_message = Clock::now();
    for (;;) {
      const auto now = Clock::now();
      if (now >= o_.deadline) return;
      if (now >= next_step) {
        if (!StepAndRequest()) return;
        next_step += kLoadStepInterval;
        if (next_step < now) next_step = now + kLoadStepInterval;  // fell behind: skip
      }
      const auto wait = std::min({next_step, o_.deadline, Clock::now() + kReceiveSlice});
      const StreamClient::Received r = client_.Receive(
          std::max(milliseconds(1), std::chrono::ceil<milliseconds>(wait - Clock::now())));
      AccountBytes();
      if (r.status == StreamClient::Status::kTimeout) {
        if (requests_.open() > 0 && Clock::now() - last_message > kSilenceTimeout) {
          Error("timeout", "no message for " + std::to_string(kSilenceTimeout.count()) + " ms");
          client_.Close();
          return;
        }
        continue;
      }
      last_message = Clock::now();
      if (r.status != StreamClient::Status::kOk) {
        const char* kind = r.status == StreamClient::Status::kClosed       ? "closed"
                           : r.status == StreamClient::Status::kBadFrame   ? "bad_frame"
                           : r.status == StreamClient::Status::kBadMessage ? "bad_message"
                                                                           : "receive";
        Error(kind, r.error,
              r.status == StreamClient::Status::kBadFrame ||
                  r.status == StreamClient::Status::kBadMessage);
        client_.Close();
        return;
      }
      if (!OnMessage(r.message)) {
        client_.Close();
        return;
      }
    }
  }

  bool StepAndRequest() {
    const glm::dvec3 pos = requests_.open() == 0 && !stepped_
                               ? mover_->position()
                               : mover_->Step(kLoadStepInterval.count() / 1000.0);
    stepped_ = true;
    ViewRegion view = MakeViewRegion(*world_, pos, o_.radius, next_id_, o_.lod);
    // Same view, same chunks: what is open (or done) already covers it, as a game
    // client re-requests only when its view changes.
    if (view.keys == last_keys_) return true;
    ++next_id_;
    last_keys_ = view.keys;
    for (const uint32_t id : requests_.CancelAll()) {
      if (const Status sent = client_.Send(p::Cancel{id}, kConnectTimeout); !sent) {
        Error("send", sent.error());
        return false;
      }
      ++c_->cancels;
    }
    // The server allows max_requests_in_flight; cancelled ones close quickly, so wait
    // for one to close rather than be refused.
    const uint32_t limit = world_->limits.max_requests_in_flight;
    if (limit > 0 && requests_.open() >= limit) {
      last_keys_.clear();  // try again at the next step
      return true;
    }
    ForgetFarChunks(pos);
    std::vector<ChunkKey> held;
    for (const ChunkKey& k : view.keys) {
      if (held_.count(k)) held.push_back(k);  // the server resends it if its mask changed
    }
    // The request must fit the server's frame and held-list limits: keep the nearest.
    const size_t cap = HeldListCap(world_->limits);
    if (held.size() > cap) {
      SortNearestFirst(&held, pos, world_->voxel_size, static_cast<int>(world_->chunk_size));
      held.resize(cap);
    }
    for (const ChunkKey& k : held) {
      const HeldEntry& h = held_.at(k);
      view.request.held.push_back({k, h.hash, h.coarser_mask});
    }
    Expected<RegionReceiver> receiver =
        RegionReceiver::Create(view.request, *world_, kMaxViewChunks);
    if (!receiver) {
      Error("request", "cannot request the view region: " + receiver.error());
      return false;
    }
    const auto sent = Clock::now();
    if (const Status sent_request = client_.Send(view.request, kConnectTimeout); !sent_request) {
      Error("send", sent_request.error());
      return false;
    }
    requests_.Sent(std::move(*receiver), sent);
    SyncTally();
    return true;
  }

  void ForgetFarChunks(const glm::dvec3& pos) {
    const double keep = o_.radius + kHeldKeepChunks * world_->voxel_size * world_->chunk_size;
    const int cs = static_cast<int>(world_->chunk_size);
    std::erase_if(held_, [&](const auto& entry) {
      // The centre of the chunk at its level (a level-l chunk is 2^l chunks wide).
      const ChunkKey& k = entry.first;
      const double width = world_->voxel_size * (cs << k.level);
      const glm::dvec3 centre = (glm::dvec3(k.x, k.y, k.z) + 0.5) * width;
      const glm::dvec3 d = centre - pos;
      return glm::dot(d, d) > keep * keep;
    });
  }

  // False if the connection must be dropped.
  bool OnMessage(const p::ServerMessage& message) {
    using Kind = LoadRequests::Event::Kind;
    const LoadRequests::Event e = requests_.OnMessage(message);
    SyncTally();
    switch (e.kind) {
      case Kind::kNone:
        return true;
      case Kind::kChunk:
        ++c_->chunks;
        c_->mesh_bytes += e.mesh_bytes;
        c_->triangles += e.triangles;
        c_->canonical_bytes += e.canonical_bytes;
        c_->decode_ns += static_cast<uint64_t>(e.decode_seconds * 1e9);
        held_[e.key] = {e.hash, e.coarser_mask};
        if (e.first) r_->first_chunk.push_back({Seconds(e.sent), Ms(Clock::now() - e.sent)});
        return true;
      case Kind::kCompleted:
        r_->region.push_back({Seconds(e.sent), Ms(Clock::now() - e.sent)});
        return true;
      case Kind::kCancelled:
        return true;
      case Kind::kProblem:
        Error(e.problem, e.message, e.violation);
        return true;
      case Kind::kDrop:
        Error(e.problem, e.message, e.violation);
        return false;
    }
    return false;
  }

  // Adds what the requests' tally gained since the last call to the shared counters.
  void SyncTally() {
    const LoadTally& t = requests_.tally();
    c_->requests += t.requests - synced_.requests;
    c_->completed += t.completed - synced_.completed;
    c_->cancelled += t.cancelled - synced_.cancelled;
    c_->failed += t.failed - synced_.failed;
    c_->abandoned += t.abandoned - synced_.abandoned;
    synced_ = t;
  }

  double Seconds(Clock::time_point t) const {
    return std::chrono::duration<double>(t - o_.start).count();
  }

  const LoadClientOptions& o_;
  LoadCounters* c_;
  LoadClientResult* r_;
  StreamClient client_;
  std::optional<p::WorldInfo> world_;
  std::optional<MovePattern> mover_;
  bool stepped_ = false;
  struct HeldEntry {
    uint64_t hash = 0;
    uint32_t coarser_mask = 0;
  };
  std::map<ChunkKey, HeldEntry> held_;
  LoadRequests requests_;            // of the current connection
  LoadTally synced_;                 // requests_'s tally as last added to the counters
  std::vector<ChunkKey> last_keys_;  // of the last request sent on this connection
  uint32_t next_id_ = 1;
  uint64_t bytes_seen_ = 0;
};

}  // namespace

LoadClientResult LoadClient::Run() {
  LoadClientResult result;
  Session(options_, counters_, &result).Run();
  return result;
}

}  // namespace cave
