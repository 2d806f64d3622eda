#include "client/fetch_stream.h"

#include <algorithm>
#include <cstdio>
#include <variant>

#include "client/net/handshake.h"

namespace cave {
namespace {

namespace p = protocol;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Progress on stderr is redrawn this often (the wait for a message is sliced by it).
constexpr milliseconds kProgressInterval{200};
// Errors listed on stderr; all of them are counted and kept.
constexpr size_t kMaxErrorsPrinted = 20;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

FetchStream::FetchStream(StreamClient* client, bool quiet, milliseconds timeout,
                         MeshEncoding encoding)
    : client_(client), quiet_(quiet), timeout_(timeout), encoding_(encoding) {}

void FetchStream::Fail(const std::string& error) {
  if (errors_.size() < kMaxErrorsPrinted) {
    std::fprintf(stderr, "%scave-client fetch: %s\n", progress_shown_ ? "\n" : "", error.c_str());
    progress_shown_ = false;
  }
  errors_.push_back(error);
}

bool FetchStream::Handshake() {
  Expected<p::WorldInfo> info = cave::Handshake(client_, "cave-client fetch", timeout_, encoding_);
  if (!info) {
    Fail(info.error());
    return false;
  }
  info_ = *info;
  return true;
}

bool FetchStream::Stream(const p::RegionRequest& request, RegionReceiver* receiver) {
  receiver_ = receiver;
  expected_ = receiver->keys().size();
  start_ = Clock::now();
  if (cave::Status sent = client_->Send(request, timeout_); !sent) {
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
        if (cave::Status sent = client_->Send(p::Ping{++nonce}, timeout_); !sent) {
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

void FetchStream::EndProgress() {
  if (progress_shown_) std::fprintf(stderr, "\n");
  progress_shown_ = false;
}

std::string FetchStream::encodings() const {
  std::string out;
  for (const std::string& e : encodings_) out += (out.empty() ? "" : ",") + e;
  return out;
}

const p::ChunkData* FetchStream::data(const ChunkKey& key) const {
  const auto it = slots_.find(key);
  return it != slots_.end() ? &it->second.data : nullptr;
}

const ChunkMesh* FetchStream::mesh(const ChunkKey& key) const {
  const auto it = slots_.find(key);
  return it != slots_.end() ? &it->second.mesh : nullptr;
}

void FetchStream::OnChunk(const p::ChunkData& chunk) {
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
  float_bytes_ += decoded.positions.size() * 24 + decoded.triangles.size() * 12;
  slots_.insert_or_assign(chunk.key, Received{chunk, std::move(decoded)});
}

bool FetchStream::OnComplete(const p::RegionComplete& done) {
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
  if (missing.size() > 3) Fail(std::to_string(missing.size()) + " chunks missing or failed in all");
  return errors_.empty();
}

void FetchStream::ShowProgress() {
  last_progress_ = Clock::now();
  if (quiet_) return;
  std::fprintf(stderr, "\rfetching: %zu / %zu chunks, %.2f MB, %.1f s", received_, expected_,
               static_cast<double>(mesh_bytes_) / 1e6, SecondsSince(start_));
  progress_shown_ = true;
}

}  // namespace cave
