#include "client/region_receiver.h"

#include <set>
#include <utility>

#include "client/chunk_check.h"

namespace cave {
namespace {

namespace p = protocol;

}  // namespace

bool RegionReceiver::Outcome::violation() const {
  switch (event) {
    case Event::kBadChunk:
    case Event::kNotInRegion:
    case Event::kDuplicate:
    case Event::kLate:
    case Event::kMismatch:
      return true;
    default:
      return false;
  }
}

Expected<RegionReceiver> RegionReceiver::Create(const p::RegionRequest& request,
                                                const p::WorldInfo& world, uint64_t max_chunks) {
  p::RegionChunks chunks = p::ChunksOfRequest(request, world, max_chunks);
  if (!chunks.ok()) return Unexpected(chunks.message);
  // A held entry can be skipped only if it names a chunk of the region with its mask.
  std::set<std::pair<ChunkKey, uint32_t>> region;
  for (const CoverChunk& c : chunks.chunks) region.insert({c.key, c.coarser_mask});
  size_t held = 0;
  for (const p::HeldChunk& h : request.held) held += region.count({h.key, h.coarser_mask});
  return RegionReceiver(world, request.request_id, std::move(chunks.chunks), held);
}

RegionReceiver::RegionReceiver(const p::WorldInfo& world, uint32_t id,
                               std::vector<CoverChunk> chunks, size_t held_in_region)
    : world_(world), id_(id), chunks_(std::move(chunks)), held_in_region_(held_in_region) {
  keys_.reserve(chunks_.size());
  for (const CoverChunk& c : chunks_) {
    keys_.push_back(c.key);
    slots_.emplace(c.key, Slot{c.coarser_mask, false});
  }
}

RegionReceiver::Outcome RegionReceiver::End(Event event, std::string message, std::string kind) {
  ended_ = true;
  return {event, std::move(message), std::move(kind)};
}

RegionReceiver::Outcome RegionReceiver::OnChunk(const p::ChunkData& chunk, ChunkMesh* decoded,
                                                ChunkCheckInfo* info) {
  const std::string name = "chunk " + chunk.key.ToString();
  if (ended_) {
    return {Event::kLate, name + " for request " + std::to_string(id_) + " after it ended", "late"};
  }
  const auto slot = slots_.find(chunk.key);
  if (slot == slots_.end()) {
    return {Event::kNotInRegion, name + " is not in the region of request " + std::to_string(id_),
            "not_in_region"};
  }
  if (slot->second.coarser_mask != chunk.coarser_mask) {
    return {Event::kNotInRegion,
            name + " came with coarser mask " + std::to_string(chunk.coarser_mask) +
                "; the cover of request " + std::to_string(id_) + " gives it " +
                std::to_string(slot->second.coarser_mask),
            "not_in_region"};
  }
  if (slot->second.arrived) return {Event::kDuplicate, name + " was sent twice", "duplicate"};
  ++received_;
  std::string kind;
  if (Status checked = CheckChunk(chunk, world_, &kind, decoded, info); !checked) {
    return {Event::kBadChunk, checked.error(), std::move(kind)};
  }
  slot->second.arrived = true;
  return {Event::kChunk, "", ""};
}

RegionReceiver::Outcome RegionReceiver::OnComplete(const p::RegionComplete& done) {
  if (ended_) {
    return {Event::kLate, "RegionComplete for request " + std::to_string(id_) + " after it ended",
            "late"};
  }
  if (done.cancelled) return End(Event::kCancelled);
  if (done.chunks_total != keys_.size() || done.chunks_sent != received_ ||
      done.chunks_sent + done.chunks_skipped != done.chunks_total ||
      done.chunks_skipped > held_in_region_) {
    return End(Event::kMismatch,
               "RegionComplete of request " + std::to_string(id_) + " says " +
                   std::to_string(done.chunks_total) + " chunks, " +
                   std::to_string(done.chunks_sent) + " sent, " +
                   std::to_string(done.chunks_skipped) + " skipped; the region has " +
                   std::to_string(keys_.size()) + " (" + std::to_string(held_in_region_) +
                   " held) and " + std::to_string(received_) + " arrived",
               "complete_mismatch");
  }
  return End(Event::kComplete);
}

RegionReceiver::Outcome RegionReceiver::OnError(const p::Error& error) {
  const std::string kind = std::string("server_") + p::ErrorCodeName(error.code);
  // An old server sends no scope: its message-level codes are the same.
  const p::ErrorScope scope = error.scope != p::ErrorScope::kUnspecified
                                  ? error.scope
                                  : p::ScopeOf(error.code, error.fatal);
  if (scope == p::ErrorScope::kMessage) return {Event::kIgnored, ServerErrorText(error), kind};
  if (ended_)
    return {Event::kLate,
            "an Error for request " + std::to_string(id_) +
                " after it ended: " + ServerErrorText(error),
            "late"};
  return End(Event::kError, ServerErrorText(error), kind);
}

std::vector<ChunkKey> RegionReceiver::Missing() const {
  std::vector<ChunkKey> missing;
  for (const auto& [key, slot] : slots_) {
    if (!slot.arrived) missing.push_back(key);
  }
  return missing;
}

std::string ServerErrorText(const p::Error& error) {
  return std::string("server error ") + p::ErrorCodeName(error.code) +
         (error.fatal ? " (fatal)" : "") + ": " + error.message;
}

}  // namespace cave
