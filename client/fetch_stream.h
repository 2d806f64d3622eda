// The streaming half of `cave-client fetch`: the handshake, one RegionRequest and every
// message until its RegionComplete, with progress on stderr, keep-alive pings while a
// cold region keeps the server busy, and a timeout when the server falls silent. Every
// message is judged by the request's RegionReceiver (the checks all clients share);
// the chunks that pass are kept, decoded, for the output tail (region_output.h).
//
// Thread safety: none; one FetchStream belongs to one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "client/net/stream_client.h"
#include "client/region_receiver.h"
#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_mesh.h"
#include "common/protocol/messages.h"

namespace cave {

class FetchStream {
 public:
  // `client` (connected, not owned) must outlive the stream. `quiet`: no progress line.
  // `timeout`: for each send and for the server's silence.
  FetchStream(StreamClient* client, bool quiet, std::chrono::milliseconds timeout,
              MeshEncoding encoding);

  // Hello and WorldInfo. False (the reason recorded in errors()) if the server refuses or
  // speaks another protocol version.
  bool Handshake();

  // Sends `request` and receives until its RegionComplete or a failure, every message
  // judged by `receiver` (made for `request`; it must outlive the call). True if the
  // region arrived whole and every chunk passed; otherwise the reasons are in errors().
  bool Stream(const protocol::RegionRequest& request, RegionReceiver* receiver);

  // Ends the progress line, if one is showing.
  void EndProgress();

  const protocol::WorldInfo& info() const { return info_; }
  // Every failure, in order (the first kMaxErrorsPrinted were also printed).
  const std::vector<std::string>& errors() const { return errors_; }
  uint64_t hash_failures() const { return hash_failures_; }
  // Bytes of the chunks' meshes as sent (in their wire encoding).
  uint64_t mesh_bytes() const { return mesh_bytes_; }
  // Canonical bytes decoded from another encoding than raw, and the time it took.
  uint64_t canonical_bytes() const { return canonical_bytes_; }
  double decode_seconds() const { return decode_seconds_; }
  // The chunks' encodings, comma-separated ("meshopt"; "raw" from an older server).
  std::string encodings() const;
  // What the chunks would take as raw float buffers (float3 position + float3 normal per
  // vertex, three u32 indices per triangle), for comparison.
  uint64_t float_bytes() const { return float_bytes_; }
  size_t received() const { return received_; }
  double seconds_to_first_chunk() const { return first_chunk_seconds_; }
  // The received chunk of `key` that passed its checks and its decoded mesh, or nullptr.
  const protocol::ChunkData* data(const ChunkKey& key) const;
  const ChunkMesh* mesh(const ChunkKey& key) const;

 private:
  struct Received {
    protocol::ChunkData data;
    ChunkMesh mesh;
  };

  void Fail(const std::string& error);
  void OnChunk(const protocol::ChunkData& chunk);
  bool OnComplete(const protocol::RegionComplete& done);
  void ShowProgress();

  StreamClient* client_;
  bool quiet_;
  std::chrono::milliseconds timeout_;
  MeshEncoding encoding_;  // asked for in the Hello
  protocol::WorldInfo info_;
  RegionReceiver* receiver_ = nullptr;
  std::map<ChunkKey, Received> slots_;  // the chunks that passed
  size_t expected_ = 0, received_ = 0;
  uint64_t hash_failures_ = 0, mesh_bytes_ = 0, float_bytes_ = 0, canonical_bytes_ = 0;
  double decode_seconds_ = 0;
  std::set<std::string> encodings_;
  double first_chunk_seconds_ = 0;
  std::vector<std::string> errors_;
  bool progress_shown_ = false;
  std::chrono::steady_clock::time_point start_, last_send_, last_message_, last_progress_;
};

}  // namespace cave
