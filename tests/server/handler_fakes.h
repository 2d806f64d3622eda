// Test doubles for RequestHandler (unit tests and the fuzz target): a ChunkSource that
// keeps the jobs for the caller to complete, an output that records messages, and a
// poster that queues closures.
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_encoding.h"
#include "common/protocol/messages.h"
#include "server/chunk_job.h"
#include "server/request_handler.h"

namespace cave::testing {

class FakeSource : public ChunkSource {
 public:
  void Submit(ChunkJob job) override { jobs.push_back(std::move(job)); }
  void Sweep(uint64_t connection) override {
    ++sweeps;
    std::vector<ChunkJob> kept;
    for (ChunkJob& j : jobs) {
      if (j.connection == connection && j.cancelled->load()) {
        j.done(nullptr);
      } else {
        kept.push_back(std::move(j));
      }
    }
    jobs = std::move(kept);
  }
  // Completes job i with a chunk whose hash is `hash` (and bytes naming it).
  void Complete(size_t i, uint64_t hash) {
    ChunkJob job = std::move(jobs.at(i));
    jobs.erase(jobs.begin() + static_cast<std::ptrdiff_t>(i));
    auto chunk = std::make_shared<CachedChunk>();
    chunk->hash = hash;
    chunk->encoding = job.encoding;
    chunk->bytes = "chunk " + job.key.ToString();
    last = chunk;
    job.done(chunk);
  }

  // Completes job i with a real (empty) chunk: the canonical encoding of a mesh without
  // triangles for the job's key in the job's wire encoding, and its true hash, as a
  // client's checks expect.
  void CompleteValid(size_t i, int chunk_size, uint32_t generator_version) {
    ChunkJob job = std::move(jobs.at(i));
    jobs.erase(jobs.begin() + static_cast<std::ptrdiff_t>(i));
    ChunkMesh mesh;
    mesh.key = job.key;
    mesh.chunk_size = chunk_size;
    auto chunk = std::make_shared<CachedChunk>();
    const std::string canonical = EncodeChunk(mesh, generator_version);
    chunk->encoding = job.encoding;
    chunk->bytes = EncodeMesh(canonical, job.encoding);
    chunk->hash = HashBytes(canonical);
    chunk->empty = true;
    job.done(chunk);
  }

  std::vector<ChunkJob> jobs;
  std::shared_ptr<const CachedChunk> last;  // the chunk Complete made last
  int sweeps = 0;
};

class FakeOutput : public HandlerOutput {
 public:
  void Send(protocol::ServerMessage message) override { sent.push_back(std::move(message)); }
  uint64_t QueuedBytes() const override { return queued; }
  void Close() override { closed = true; }

  template <typename T>
  std::vector<T> All() const {
    std::vector<T> out;
    for (const auto& m : sent) {
      if (const T* t = std::get_if<T>(&m)) out.push_back(*t);
    }
    return out;
  }

  std::vector<protocol::ServerMessage> sent;
  uint64_t queued = 0;
  bool closed = false;
};

// Poster whose closures run when the test says so, as a strand would run them later.
class FakeStrand {
 public:
  Poster poster() {
    return [this](std::function<void()> fn) { pending_.push_back(std::move(fn)); };
  }
  void Run() {
    while (!pending_.empty()) {
      auto fn = std::move(pending_.front());
      pending_.pop_front();
      fn();
    }
  }

 private:
  std::deque<std::function<void()>> pending_;
};

}  // namespace cave::testing
