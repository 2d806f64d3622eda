// The client's side of one RegionRequest, socket-free: the mirror of the server's
// RequestHandler. It is built from the request and the server's WorldInfo (so it knows
// the request's chunk set, by the same rule the server applies:
// common/protocol/region_chunks.h), takes the decoded server messages that belong to the
// request, and says what each one means. fetch, record/replay and load all stream
// through it, so every client checks a region the same way:
//  - a chunk must carry this request's id, be in the region (its key, level included),
//    carry the coarser mask the region gives it (else kNotInRegion: it was made for
//    another cover), arrive once, and pass CheckChunk (its wire encoding decoded, hash
//    over the canonical bytes, decodable, right key, chunk size and generator);
//  - RegionComplete ends the request: cancelled, or complete when its counts agree with
//    what arrived (total = the region's chunks, sent = the chunks received, sent +
//    skipped = total, skipped at most the held entries naming a region chunk's key and
//    mask);
//  - a request-scoped Error ends it (no RegionComplete follows, protocol.proto); a
//    message-scoped one (DUPLICATE_REQUEST, UNKNOWN_REQUEST: the server ignored one of
//    our messages) does not.
// After the request has ended every further message for it is a protocol violation.
//
// Thread safety: none; one receiver belongs to one thread.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "client/chunk_check.h"
#include "common/base/expected.h"
#include "common/chunk/chunk_key.h"
#include "common/chunk/chunk_mesh.h"
#include "common/chunk/lod_cover.h"
#include "common/protocol/messages.h"
#include "common/protocol/region_chunks.h"

namespace cave {

class RegionReceiver {
 public:
  enum class Event {
    kChunk,        // a chunk of the region passed every check
    kBadChunk,     // a chunk that failed CheckChunk (`kind`: "hash", "decode", "header")
    kNotInRegion,  // a chunk whose key is not in the region
    kDuplicate,    // a chunk that arrived before
    kLate,         // a message for the request after it ended
    kComplete,     // RegionComplete agreeing with what arrived: the request succeeded
    kMismatch,     // RegionComplete whose counts disagree with what arrived: ended
    kCancelled,    // RegionComplete{cancelled}: ended
    kError,        // a request-scoped server Error: ended
    kIgnored,      // a message-scoped server Error: the request goes on
  };
  struct Outcome {
    Event event = Event::kChunk;
    // For people: what was wrong, naming the chunk or the counts ("" for kChunk and
    // kComplete).
    std::string message;
    // A short tag for counting problems: "hash", "decode", "header", "not_in_region",
    // "duplicate", "late", "complete_mismatch", "server_<code>" ("" when fine).
    std::string kind;

    // The event is a protocol violation by the server (a validation failure).
    bool violation() const;
  };

  // The receiver of `request` as sent to a server announcing `world`, enumerating at
  // most `max_chunks` chunks (the client's own bound; the chunk set does not depend on
  // it). On failure (a region the server refuses by the shared rule, or over
  // `max_chunks`) returns the rule's reason (protocol::RegionChunks::message).
  static Expected<RegionReceiver> Create(const protocol::RegionRequest& request,
                                         const protocol::WorldInfo& world, uint64_t max_chunks);

  uint32_t request_id() const { return id_; }
  // The region's chunks, nearest-first to the focus (the server's order), and each one's
  // coarser mask (in the same order; 0 for every chunk of a plain region).
  const std::vector<ChunkKey>& keys() const { return keys_; }
  const std::vector<CoverChunk>& chunks() const { return chunks_; }
  bool Contains(const ChunkKey& key) const { return slots_.count(key) != 0; }

  // A chunk with this request's id. `decoded` (may be null) receives the mesh of a chunk
  // that passes (kChunk), so a caller that keeps it does not decode twice; `info` (may
  // be null) CheckChunk's figures (decode time, triangles) for a chunk that was checked.
  Outcome OnChunk(const protocol::ChunkData& chunk, ChunkMesh* decoded = nullptr,
                  ChunkCheckInfo* info = nullptr);
  Outcome OnComplete(const protocol::RegionComplete& done);
  // An Error naming this request's id.
  Outcome OnError(const protocol::Error& error);

  // The request has ended (complete, cancelled, mismatched or by an Error).
  bool ended() const { return ended_; }
  size_t received() const { return received_; }
  // The region's chunks that have not arrived (or failed their checks), in key order.
  std::vector<ChunkKey> Missing() const;

 private:
  RegionReceiver(const protocol::WorldInfo& world, uint32_t id, std::vector<CoverChunk> chunks,
                 size_t held_in_region);
  Outcome End(Event event, std::string message = "", std::string kind = "");

  protocol::WorldInfo world_;
  uint32_t id_ = 0;
  std::vector<ChunkKey> keys_;
  std::vector<CoverChunk> chunks_;
  struct Slot {
    uint32_t coarser_mask = 0;
    bool arrived = false;  // arrived and passed
  };
  std::map<ChunkKey, Slot> slots_;
  size_t held_in_region_ = 0;
  size_t received_ = 0;  // chunks that arrived for a key of the region, once each
  bool ended_ = false;
};

// "server error CODE (fatal): message", the way every client prints a server Error.
std::string ServerErrorText(const protocol::Error& error);

}  // namespace cave
