// What the server's instrumentation costs on its hot paths (server/server_stats.h,
// server/histogram.h) and what one scrape costs (server/metrics.h). Run:
//
//   build/release/bin/metrics_bench
//
// Per sent chunk the server does one CountChunk (four relaxed fetch_adds) and, for
// the first chunk of a request, one Observe; per generated chunk ObserveGeneration
// (eight Observes). Compare with the ~40 ms of generating a chunk and the tens of
// microseconds of framing and writing one from the cache.
//
// BM_HandlerWarmChunk is that hot path itself, A/B in one binary: the request handler
// serving 64-chunk regions from a warm cache (every job answered at once with a 16 kB
// chunk) into an output that serializes and frames each message as the session does,
// with ServerStats (stats:1) and without (stats:0, the handler then counts nothing).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"
#include "server/metrics.h"
#include "server/request_handler.h"
#include "server/server_stats.h"
#include "tests/server/handler_fakes.h"

namespace cave {
namespace {

ServerStats& Stats() {
  static ServerStats stats;
  return stats;
}

void BM_CountChunk(benchmark::State& state) {
  for (auto _ : state) Stats().CountChunk(MeshEncoding::kRaw, 4096, 200);
}
BENCHMARK(BM_CountChunk)->Threads(1)->Threads(2)->Threads(4);

void BM_HistogramObserve(benchmark::State& state) {
  double v = 0.0001;
  for (auto _ : state) {
    Stats().region_latency.Observe(v);
    v = v < 100 ? v * 1.7 : 0.0001;  // walk over the buckets
  }
}
BENCHMARK(BM_HistogramObserve)->Threads(1)->Threads(2)->Threads(4);

void BM_ObserveGeneration(benchmark::State& state) {
  ChunkStats c;
  c.wall.classify = 0.01;
  c.wall.cleanup = 0.004;
  c.wall.octree = 0.003;
  c.wall.mesh = 0.008;
  c.wall.smooth = 0.012;
  c.wall.encode = 0.013;
  c.triangles = 2000;
  for (auto _ : state) Stats().ObserveGeneration(c, 0.0003, 30000);
}
BENCHMARK(BM_ObserveGeneration)->Threads(1)->Threads(2);

void BM_RenderMetrics(benchmark::State& state) {
  protocol::WorldInfo world;
  world.world_name = "default";
  MetricsView view;
  view.stats = &Stats();
  view.world = &world;
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = RenderMetrics(view);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RenderMetrics);

// A source whose every job is a cache hit: done at once (through the strand, as the
// scheduler's callbacks arrive) with the same chunk.
class WarmSource : public ChunkSource {
 public:
  WarmSource() {
    auto c = std::make_shared<CachedChunk>();
    c->hash = 0x1234;
    c->bytes.assign(16 * 1024, 'm');
    chunk_ = std::move(c);
  }
  void Submit(ChunkJob job) override { job.done(chunk_); }
  void Sweep(uint64_t) override {}

 private:
  std::shared_ptr<const CachedChunk> chunk_;
};

// Serializes and frames what it is sent, as Session::Send does, and drops it.
class FramingOutput : public HandlerOutput {
 public:
  void Send(protocol::ServerMessage message) override {
    frame_.clear();
    AppendFrame(SerializeServerMessage(message), &frame_);
    bytes += frame_.size();
    if (std::holds_alternative<protocol::RegionComplete>(message)) ++completed;
  }
  uint64_t QueuedBytes() const override { return 0; }
  void Close() override {}

  uint64_t bytes = 0, completed = 0;

 private:
  std::string frame_;
};

void BM_HandlerWarmChunk(benchmark::State& state) {
  const bool with_stats = state.range(0) != 0;
  protocol::WorldInfo world;
  world.voxel_size = 0.5;
  world.chunk_size = 32;  // 16 m chunks
  world.bounds_min = glm::dvec3(-64);
  world.bounds_max = glm::dvec3(64);
  ServerConfig config;
  ServerStats stats;
  WarmSource source;
  FramingOutput output;
  testing::FakeStrand strand;
  RequestHandler handler(config, world, 1, &source, &output, strand.poster(),
                         with_stats ? &stats : nullptr);
  handler.OnMessage(protocol::Hello{protocol::kProtocolVersion, "bench"});
  protocol::RegionRequest request;
  request.kind = protocol::RegionRequest::Kind::kBox;
  request.box_min = glm::dvec3(-31);  // 4 x 4 x 4 chunks
  request.box_max = glm::dvec3(31);
  uint32_t id = 0;
  for (auto _ : state) {
    request.request_id = ++id;
    const uint64_t before = output.completed;
    handler.OnMessage(request);
    while (output.completed == before) strand.Run();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 64);  // chunks
  state.counters["MB/s"] =
      benchmark::Counter(static_cast<double>(output.bytes) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HandlerWarmChunk)->ArgName("stats")->Arg(0)->Arg(1);

}  // namespace
}  // namespace cave
