// The requests of one load-test connection, socket-free: which are open, which we have
// cancelled, and how each one ended. LoadClient sends and receives; this decides what
// every server message means for the requests, so that the accounting can be tested
// under every interleaving of moves, Cancels, chunks and RegionCompletes.
//
// Accounting (exact): every request Sent ends in exactly one of
//   completed  RegionComplete not cancelled, agreeing with what arrived (a Cancel we
//              sent may have crossed it on the wire: the request still completed),
//   cancelled  RegionComplete{cancelled},
//   failed     a request-scoped server Error, or a RegionComplete that disagrees,
//   abandoned  still open when the connection ended (Abandon),
// so requests == completed + cancelled + failed + abandoned + open() at all times.
// Chunks are checked by each request's RegionReceiver.
//
// Thread safety: none; belongs to its connection's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "client/region_receiver.h"
#include "common/protocol/messages.h"

namespace cave {

struct LoadTally {
  uint64_t requests = 0, completed = 0, cancelled = 0, failed = 0, abandoned = 0;
};

class LoadRequests {
 public:
  using Clock = std::chrono::steady_clock;

  // What one server message meant.
  struct Event {
    enum class Kind {
      kNone,       // nothing for the requests (Pong, a harmless crossed Cancel)
      kChunk,      // a valid chunk: `key`, `hash`; `first` if its request's first
      kCompleted,  // a request completed: `sent` is when it was sent
      kCancelled,  // a request ended cancelled
      kProblem,    // a protocol violation or a server Error: `kind`, `message`
      kDrop,       // the connection must be dropped (fatal Error, Goodbye, unexpected)
    };
    Kind kind = Kind::kNone;
    uint32_t request_id = 0;
    ChunkKey key;
    uint64_t hash = 0;
    uint32_t coarser_mask = 0;  // kChunk: the mask it was made for
    uint64_t mesh_bytes = 0;
    uint64_t triangles = 0;        // kChunk: of the decoded chunk
    uint64_t canonical_bytes = 0;  // kChunk: decoded from another encoding than raw
    double decode_seconds = 0;     // kChunk: wire encoding to canonical bytes
    bool first = false;
    bool violation = false;  // kProblem/kDrop caused by the server breaking the protocol
    Clock::time_point sent;
    std::string problem, message;  // kProblem/kDrop: a short tag and a text for people
  };

  // A request was sent at `at`.
  void Sent(RegionReceiver receiver, Clock::time_point at);
  // Marks every open request not yet cancelled as cancelled by us and returns their ids
  // (the caller sends the Cancels).
  std::vector<uint32_t> CancelAll();
  // Interprets one message from the server.
  Event OnMessage(const protocol::ServerMessage& message);
  // The connection ended: every open request is abandoned. The tally stays.
  void Abandon();

  size_t open() const { return open_.size(); }
  const LoadTally& tally() const { return tally_; }

 private:
  struct Open {
    RegionReceiver receiver;
    Clock::time_point sent;
    bool any_chunk = false, cancel_sent = false;
  };

  Event OnChunk(const protocol::ChunkData& chunk);
  Event OnComplete(const protocol::RegionComplete& done);
  Event OnError(const protocol::Error& error);
  // The request ended: count it, forget it, and remember a Cancel that may cross.
  void Ended(std::map<uint32_t, Open>::iterator it, uint64_t LoadTally::*outcome);

  std::map<uint32_t, Open> open_;
  // Requests that ended while a Cancel of ours was on its way: the server answers that
  // Cancel with UNKNOWN_REQUEST, which is expected.
  std::set<uint32_t> raced_cancels_;
  LoadTally tally_;
};

}  // namespace cave
