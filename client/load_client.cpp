#include "client/load_client.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <set>
#include <thread>
#include <variant>

#include "client/chunk_check.h"
#include "client/net/handshake.h"
#include "client/net/stream_client.h"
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

struct OpenRequest {
  std::set<ChunkKey> keys, received;
  Clock::time_point sent;
  bool any_chunk = false, cancel_sent = false;
};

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
    std::string error;
    if (!client_.Connect(o_.host, o_.port, kConnectTimeout, &error)) {
      Error("connect", error);
      return false;
    }
    std::optional<p::WorldInfo> info =
        Handshake(&client_, "cave-client load", kConnectTimeout, &error);
    AccountBytes();
    if (!info) {
      Error("handshake", error);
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
    open_.clear();
    raced_cancels_.clear();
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
        if (!open_.empty() && Clock::now() - last_message > kSilenceTimeout) {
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
    const glm::dvec3 pos = open_.empty() && !stepped_
                               ? mover_->position()
                               : mover_->Step(kLoadStepInterval.count() / 1000.0);
    stepped_ = true;
    ViewRegion view = MakeViewRegion(*world_, pos, o_.radius, next_id_);
    // Same view, same chunks: what is open (or done) already covers it, as a game
    // client re-requests only when its view changes.
    if (view.keys == last_keys_) return true;
    ++next_id_;
    last_keys_ = view.keys;
    std::string error;
    for (auto& [id, open] : open_) {
      if (open.cancel_sent) continue;
      if (!client_.Send(p::Cancel{id}, kConnectTimeout, &error)) {
        Error("send", error);
        return false;
      }
      open.cancel_sent = true;
      ++c_->cancels;
    }
    // The server allows max_requests_in_flight; cancelled ones close quickly, so wait
    // for one to close rather than be refused.
    const uint32_t limit = world_->limits.max_requests_in_flight;
    if (limit > 0 && open_.size() >= limit) {
      last_keys_.clear();  // try again at the next step
      return true;
    }
    ForgetFarChunks(pos);
    std::vector<ChunkKey> held;
    for (const ChunkKey& k : view.keys) {
      if (held_.count(k)) held.push_back(k);
    }
    // The request must fit the server's frame and held-list limits: keep the nearest.
    const size_t cap = HeldListCap(world_->limits);
    if (held.size() > cap) {
      SortNearestFirst(&held, pos, world_->voxel_size, static_cast<int>(world_->chunk_size));
      held.resize(cap);
    }
    for (const ChunkKey& k : held) view.request.held.push_back({k, held_.at(k)});
    const auto sent = Clock::now();
    if (!client_.Send(view.request, kConnectTimeout, &error)) {
      Error("send", error);
      return false;
    }
    ++c_->requests;
    OpenRequest& open = open_[view.request.request_id];
    open.keys.insert(view.keys.begin(), view.keys.end());
    open.sent = sent;
    return true;
  }

  void ForgetFarChunks(const glm::dvec3& pos) {
    const double keep = o_.radius + kHeldKeepChunks * world_->voxel_size * world_->chunk_size;
    const int cs = static_cast<int>(world_->chunk_size);
    std::erase_if(held_, [&](const auto& entry) {
      return SquaredDistanceToChunkCentre(entry.first, pos, world_->voxel_size, cs) > keep * keep;
    });
  }

  // False if the connection must be dropped.
  bool OnMessage(const p::ServerMessage& message) {
    if (const auto* chunk = std::get_if<p::ChunkData>(&message)) {
      OnChunk(*chunk);
      return true;
    }
    if (const auto* done = std::get_if<p::RegionComplete>(&message)) {
      OnComplete(*done);
      return true;
    }
    if (const auto* e = std::get_if<p::Error>(&message)) {
      // A Cancel that crossed its request's RegionComplete on the wire: harmless.
      if (e->code == p::ErrorCode::kUnknownRequest && raced_cancels_.erase(e->request_id) > 0) {
        return true;
      }
      Error(std::string("server_") + p::ErrorCodeName(e->code), e->message);
      open_.erase(e->request_id);
      return !e->fatal;
    }
    if (const auto* bye = std::get_if<p::Goodbye>(&message)) {
      Error("goodbye", "the server said goodbye: " + bye->reason);
      return false;
    }
    if (std::holds_alternative<p::Pong>(message)) return true;
    Error("unexpected", "unexpected message from the server", true);
    return false;
  }

  void OnChunk(const p::ChunkData& chunk) {
    auto it = open_.find(chunk.request_id);
    const std::string name = "chunk " + chunk.key.ToString();
    if (it == open_.end()) {
      Error("unknown_request",
            name + " for request " + std::to_string(chunk.request_id) + ", which is not open",
            true);
      return;
    }
    OpenRequest& open = it->second;
    if (!open.keys.count(chunk.key)) {
      Error("not_in_region", name + " is not in request " + std::to_string(chunk.request_id), true);
      return;
    }
    if (!open.received.insert(chunk.key).second) {
      Error("duplicate", name + " was sent twice", true);
      return;
    }
    std::string kind;
    if (std::string why = CheckChunk(chunk, *world_, &kind); !why.empty()) {
      Error(kind, why, true);
      return;
    }
    ++c_->chunks;
    c_->mesh_bytes += chunk.mesh.size();
    held_[chunk.key] = chunk.hash;
    if (!open.any_chunk) {
      open.any_chunk = true;
      r_->first_chunk.push_back({Seconds(open.sent), Ms(Clock::now() - open.sent)});
    }
  }

  void OnComplete(const p::RegionComplete& done) {
    auto it = open_.find(done.request_id);
    if (it == open_.end()) {
      Error("unknown_request",
            "RegionComplete for request " + std::to_string(done.request_id) + ", not open", true);
      return;
    }
    const OpenRequest& open = it->second;
    c_->chunks_skipped += done.chunks_skipped;
    if (!done.cancelled) {
      if (done.chunks_total != open.keys.size() || done.chunks_sent != open.received.size() ||
          done.chunks_sent + done.chunks_skipped != done.chunks_total) {
        Error("complete_mismatch",
              "RegionComplete of request " + std::to_string(done.request_id) + " says " +
                  std::to_string(done.chunks_total) + " chunks, " +
                  std::to_string(done.chunks_sent) + " sent, " +
                  std::to_string(done.chunks_skipped) + " skipped; the region has " +
                  std::to_string(open.keys.size()) + " and " +
                  std::to_string(open.received.size()) + " arrived",
              true);
      } else {
        ++c_->completed;
        r_->region.push_back({Seconds(open.sent), Ms(Clock::now() - open.sent)});
      }
      if (open.cancel_sent) raced_cancels_.insert(done.request_id);
    }
    open_.erase(it);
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
  std::map<ChunkKey, uint64_t> held_;
  std::map<uint32_t, OpenRequest> open_;
  std::vector<ChunkKey> last_keys_;  // of the last request sent on this connection
  std::set<uint32_t> raced_cancels_;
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
