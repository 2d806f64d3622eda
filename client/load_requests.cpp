#include "client/load_requests.h"

#include <utility>
#include <variant>

namespace cave {
namespace {

namespace p = protocol;
using Kind = LoadRequests::Event::Kind;

LoadRequests::Event Problem(uint32_t id, const RegionReceiver::Outcome& o) {
  LoadRequests::Event e;
  e.kind = Kind::kProblem;
  e.request_id = id;
  e.problem = o.kind;
  e.message = o.message;
  e.violation = o.violation();
  return e;
}

LoadRequests::Event Violation(uint32_t id, std::string problem, std::string message) {
  LoadRequests::Event e;
  e.kind = Kind::kProblem;
  e.request_id = id;
  e.problem = std::move(problem);
  e.message = std::move(message);
  e.violation = true;
  return e;
}

}  // namespace

void LoadRequests::Sent(RegionReceiver receiver, Clock::time_point at) {
  ++tally_.requests;
  const uint32_t id = receiver.request_id();
  raced_cancels_.erase(id);
  open_.insert_or_assign(id, Open{std::move(receiver), at});
}

std::vector<uint32_t> LoadRequests::CancelAll() {
  std::vector<uint32_t> ids;
  for (auto& [id, open] : open_) {
    if (open.cancel_sent) continue;
    open.cancel_sent = true;
    ids.push_back(id);
  }
  return ids;
}

void LoadRequests::Abandon() {
  tally_.abandoned += open_.size();
  open_.clear();
  raced_cancels_.clear();
}

void LoadRequests::Ended(std::map<uint32_t, Open>::iterator it, uint64_t LoadTally::*outcome) {
  ++(tally_.*outcome);
  if (it->second.cancel_sent) raced_cancels_.insert(it->first);
  open_.erase(it);
}

LoadRequests::Event LoadRequests::OnMessage(const p::ServerMessage& message) {
  if (const auto* chunk = std::get_if<p::ChunkData>(&message)) return OnChunk(*chunk);
  if (const auto* done = std::get_if<p::RegionComplete>(&message)) return OnComplete(*done);
  if (const auto* error = std::get_if<p::Error>(&message)) return OnError(*error);
  if (std::holds_alternative<p::Pong>(message)) return {};
  Event e;
  e.kind = Kind::kDrop;
  if (const auto* bye = std::get_if<p::Goodbye>(&message)) {
    e.problem = "goodbye";
    e.message = "the server said goodbye: " + bye->reason;
  } else {
    e.problem = "unexpected";
    e.message = "unexpected message from the server";
    e.violation = true;
  }
  return e;
}

LoadRequests::Event LoadRequests::OnChunk(const p::ChunkData& chunk) {
  auto it = open_.find(chunk.request_id);
  if (it == open_.end()) {
    return Violation(chunk.request_id, "unknown_request",
                     "chunk " + chunk.key.ToString() + " for request " +
                         std::to_string(chunk.request_id) + ", which is not open");
  }
  Open& open = it->second;
  ChunkCheckInfo check;
  const RegionReceiver::Outcome o = open.receiver.OnChunk(chunk, nullptr, &check);
  if (o.event != RegionReceiver::Event::kChunk) return Problem(chunk.request_id, o);
  Event e;
  e.kind = Kind::kChunk;
  e.request_id = chunk.request_id;
  e.key = chunk.key;
  e.hash = chunk.hash;
  e.coarser_mask = chunk.coarser_mask;
  e.mesh_bytes = chunk.mesh.size();
  e.triangles = check.triangles;
  e.canonical_bytes = chunk.encoding != MeshEncoding::kRaw ? check.canonical_bytes : 0;
  e.decode_seconds = check.decode_seconds;
  e.first = !open.any_chunk;
  e.sent = open.sent;
  open.any_chunk = true;
  return e;
}

LoadRequests::Event LoadRequests::OnComplete(const p::RegionComplete& done) {
  auto it = open_.find(done.request_id);
  if (it == open_.end()) {
    return Violation(
        done.request_id, "unknown_request",
        "RegionComplete for request " + std::to_string(done.request_id) + ", which is not open");
  }
  const RegionReceiver::Outcome o = it->second.receiver.OnComplete(done);
  Event e;
  e.request_id = done.request_id;
  e.sent = it->second.sent;
  switch (o.event) {
    case RegionReceiver::Event::kComplete:
      e.kind = Kind::kCompleted;
      Ended(it, &LoadTally::completed);
      return e;
    case RegionReceiver::Event::kCancelled:
      e.kind = Kind::kCancelled;
      Ended(it, &LoadTally::cancelled);
      return e;
    default:
      Ended(it, &LoadTally::failed);
      return Problem(done.request_id, o);
  }
}

LoadRequests::Event LoadRequests::OnError(const p::Error& error) {
  Event e;
  e.request_id = error.request_id;
  e.problem = std::string("server_") + p::ErrorCodeName(error.code);
  e.message = ServerErrorText(error);
  if (error.fatal) {
    Abandon();
    e.kind = Kind::kDrop;
    return e;
  }
  auto it = open_.find(error.request_id);
  if (it == open_.end()) {
    // A Cancel that crossed its request's RegionComplete on the wire: harmless.
    if (error.code == p::ErrorCode::kUnknownRequest && raced_cancels_.erase(error.request_id)) {
      return {};
    }
    e.kind = Kind::kProblem;
    return e;
  }
  const RegionReceiver::Outcome o = it->second.receiver.OnError(error);
  if (o.event == RegionReceiver::Event::kError) Ended(it, &LoadTally::failed);
  e.kind = Kind::kProblem;
  return e;
}

}  // namespace cave
