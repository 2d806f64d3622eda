// A request for one chunk, as the request handler hands it to the generation side, and
// the interface it hands it through (the Scheduler in the server, a fake in tests and
// in the fuzz target).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "common/chunk/chunk_key.h"
#include "server/chunk_cache.h"

namespace cave {

// Set once, by the owner of the request, when nobody wants the result any more (the
// request was cancelled or its connection is gone). Shared by all jobs of a request.
using CancelFlag = std::shared_ptr<std::atomic<bool>>;

struct ChunkJob {
  ChunkKey key;
  // Lower runs first among the jobs of one connection: the squared distance from the
  // request's focus to the chunk's centre (common/chunk/region.h).
  double priority = 0;
  uint64_t connection = 0;  // fairness: connections take turns
  CancelFlag cancelled;     // never null
  // Called exactly once, on any thread: with the chunk, or with nullptr if the job was
  // skipped because `cancelled` was set before it started (or the source stopped).
  ChunkCache::Done done;
  MeshEncoding encoding = MeshEncoding::kRaw;  // the wire bytes wanted
  // The coarser neighbours the chunk is made for (chunk_key.h's bits; 0 at level 0 of a
  // plain region): with the key, what the bytes are a function of.
  uint32_t coarser_mask = 0;
};

class ChunkSource {
 public:
  virtual ~ChunkSource() = default;
  // Queues a job. Thread-safe; job.done may run on any thread, even before Submit
  // returns.
  virtual void Submit(ChunkJob job) = 0;
  // Drops the connection's queued jobs whose flag is set, calling their done(nullptr),
  // so that cancelled work frees its place at once instead of when it reaches the head
  // of the queue. Thread-safe; may call done before returning.
  virtual void Sweep(uint64_t connection) = 0;
};

}  // namespace cave
