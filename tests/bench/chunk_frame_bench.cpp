// What the server does per chunk sent between its cache and the socket, before and
// after the zero-copy send: "copy" is the old path (the cached bytes copied into the
// message, into a pb::Chunk, serialised, framed: each a copy of the mesh), "head" the
// new one (SerializeChunkFrameHead; the mesh goes out as a second buffer of the gather
// write). bytes_allocated/chunk counts every heap byte the path allocates, which is
// what it copies. Run:
//   build/release/bin/chunk_frame_bench [--benchmark_min_time=1]
#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include <benchmark/benchmark.h>

#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"

namespace {

std::atomic<uint64_t> g_allocated{0};

}  // namespace

// Replacement allocation functions that count bytes. GCC sees these malloc/free pairs
// through inlining and would warn that free meets operator new.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(size_t n) {
  g_allocated.fetch_add(n, std::memory_order_relaxed);
  if (void* p = std::malloc(n > 0 ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, size_t) noexcept {
  std::free(p);
}

namespace cave {
namespace {

namespace p = protocol;

// A cached chunk of `state.range(0)` mesh bytes (14 kB: a raw chunk of the spawn
// region; 3.3 kB: meshopt).
p::ChunkData Cached(size_t size) {
  return p::ChunkData{
      7, {1, 2, 3}, 0x1234567890abcdefull, false, std::string(size, 'm'), MeshEncoding::kMeshopt};
}

void BM_ChunkFrameCopy(benchmark::State& state) {
  const p::ChunkData cached = Cached(static_cast<size_t>(state.range(0)));
  const std::string& cache_bytes = cached.mesh.str();
  const uint64_t before = g_allocated.load();
  for (auto _ : state) {
    // The old send: ChunkData{..., c.bytes} copied the cached string, then
    // SerializeServerMessage (set_mesh, SerializeAsString) and AppendFrame.
    p::ChunkData message{
        7, {1, 2, 3}, cached.hash, false, std::string(cache_bytes), MeshEncoding::kMeshopt};
    std::string frame;
    AppendFrame(SerializeServerMessage(message), &frame);
    benchmark::DoNotOptimize(frame.data());
  }
  state.counters["bytes_allocated/chunk"] =
      static_cast<double>(g_allocated.load() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ChunkFrameCopy)->Arg(3300)->Arg(14000);

void BM_ChunkFrameHead(benchmark::State& state) {
  const p::ChunkData cached = Cached(static_cast<size_t>(state.range(0)));
  const uint64_t before = g_allocated.load();
  for (auto _ : state) {
    // The new send: the message shares the cached buffer; only the head is built.
    p::ChunkData message{7, {1, 2, 3}, cached.hash, false, cached.mesh, MeshEncoding::kMeshopt};
    const std::string head = SerializeChunkFrameHead(message);
    benchmark::DoNotOptimize(head.data());
  }
  state.counters["bytes_allocated/chunk"] =
      static_cast<double>(g_allocated.load() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ChunkFrameHead)->Arg(3300)->Arg(14000);

}  // namespace
}  // namespace cave
