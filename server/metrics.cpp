#include "server/metrics.h"

#include <string>

#include "server/prometheus_writer.h"

namespace cave {
namespace {

using Type = MetricType;

uint64_t Load(const std::atomic<uint64_t>& a) {
  return a.load(std::memory_order_relaxed);
}

void Counter(PrometheusWriter& w, const char* name, const char* help, uint64_t value) {
  w.Family(name, Type::kCounter, help);
  w.Sample({}, value);
}

void Gauge(PrometheusWriter& w, const char* name, const char* help, uint64_t value) {
  w.Family(name, Type::kGauge, help);
  w.Sample({}, value);
}

void WriteCounters(PrometheusWriter& w, const ServerStats& s, const CacheCounters& cache) {
  Counter(w, "cave_connections_accepted_total", "Connections admitted.",
          Load(s.connections_accepted));
  Counter(w, "cave_connections_rejected_total",
          "Connections turned away at max_connections (SERVER_FULL).",
          Load(s.connections_rejected));
  w.Family("cave_requests_total", Type::kCounter, "Client messages received, by kind.");
  for (size_t i = 0; i < kMessageKinds; ++i) {
    w.Sample({{"kind", MessageKindName(static_cast<MessageKind>(i))}}, Load(s.messages[i]));
  }
  Counter(w, "cave_region_requests_accepted_total",
          "RegionRequests accepted (the rest were answered with an error).", Load(s.requests));
  Counter(w, "cave_chunks_generated_total",
          "Chunks generated (cache misses that ran the generator).", cache.generated);
  Counter(w, "cave_chunks_sent_total", "Chunks sent to clients.", Load(s.chunks_sent));
  Counter(w, "cave_chunks_skipped_total",
          "Chunks not sent because the client held them with the current hash.",
          Load(s.chunks_skipped));
  Counter(w, "cave_cache_hits_total", "Chunk lookups answered from the cache.", cache.hits);
  Counter(w, "cave_cache_misses_total", "Chunk lookups that generated the chunk.", cache.generated);
  Counter(w, "cave_cache_single_flight_joins_total",
          "Chunk lookups that joined a generation already running.", cache.joins);
  Counter(w, "cave_cache_evictions_total", "Cache entries dropped to keep the byte budget.",
          cache.evictions);
  w.Family("cave_chunk_sent_bytes_total", Type::kCounter,
           "Chunk mesh bytes sent in ChunkData messages (framing excluded), by encoding.");
  for (const MeshEncoding e : {MeshEncoding::kRaw, MeshEncoding::kMeshopt}) {
    w.Sample({{"encoding", MeshEncodingName(e)}}, Load(s.mesh_bytes[static_cast<size_t>(e)]));
  }
  Counter(w, "cave_socket_sent_bytes_total", "Bytes written to client sockets, framing included.",
          Load(s.bytes_sent));
  w.Family("cave_errors_total", Type::kCounter, "Error messages sent to clients, by code.");
  // Code 0 (unspecified) is never sent.
  for (size_t i = 1; i < s.errors.size(); ++i) {
    w.Sample({{"code", protocol::ErrorCodeName(static_cast<protocol::ErrorCode>(i))}},
             Load(s.errors[i]));
  }
  w.Family("cave_bad_frames_total", Type::kCounter,
           "Client frames rejected below the message level, by reason.");
  for (size_t i = 0; i < kBadFrameReasons; ++i) {
    w.Sample({{"reason", BadFrameReasonName(static_cast<BadFrameReason>(i))}},
             Load(s.bad_frames[i]));
  }
}

void WriteGauges(PrometheusWriter& w, const MetricsView& v) {
  Gauge(w, "cave_connections_open", "Connections open now.", v.open_connections);
  Gauge(w, "cave_cache_bytes", "Bytes held by the chunk cache (payloads plus overhead).",
        v.cache.bytes);
  Gauge(w, "cave_cache_entries", "Chunks held by the cache.", v.cache.entries);
  Gauge(w, "cave_jobs_queued", "Chunk jobs queued for the generation workers.", v.jobs_queued);
  Gauge(w, "cave_jobs_running", "Chunk jobs a generation worker is running.", v.jobs_running);
  Gauge(w, "cave_draining", "1 while the server drains after SIGTERM, else 0.", v.draining ? 1 : 0);
  const protocol::WorldInfo& world = *v.world;
  const std::string generator = std::to_string(world.generator_version);
  const std::string protocol_version = std::to_string(protocol::kProtocolVersion);
  const std::string seed = std::to_string(world.seed);
  w.Family("cave_build_info", Type::kGauge,
           "Always 1; the labels name the build, the generator, the protocol and the world.");
  w.Sample({{"version", CAVE_VERSION},
            {"generator_version", generator},
            {"protocol_version", protocol_version},
            {"world", world.world_name},
            {"seed", seed}},
           uint64_t{1});
}

void WriteHistograms(PrometheusWriter& w, const ServerStats& s) {
  w.Family("cave_chunk_generation_seconds", Type::kHistogram,
           "Seconds of one chunk's generation, by phase (the phases add up to the total).");
  for (size_t i = 0; i < kGenerationPhases; ++i) {
    w.HistogramSamples({{"phase", GenerationPhaseName(static_cast<GenerationPhase>(i))}},
                       s.generation[i]->Snapshot());
  }
  w.Family("cave_chunk_encode_seconds", Type::kHistogram,
           "Seconds to encode one generated chunk (canonical encoding).");
  w.HistogramSamples({}, s.encode_seconds.Snapshot());
  w.Family("cave_region_latency_seconds", Type::kHistogram,
           "Seconds from accepting a RegionRequest to its RegionComplete (completed requests).");
  w.HistogramSamples({}, s.region_latency.Snapshot());
  w.Family("cave_time_to_first_chunk_seconds", Type::kHistogram,
           "Seconds from accepting a RegionRequest to its first ChunkData.");
  w.HistogramSamples({}, s.first_chunk_latency.Snapshot());
  w.Family("cave_chunk_bytes_per_triangle", Type::kHistogram,
           "Encoded bytes per triangle of each generated chunk with triangles.");
  w.HistogramSamples({}, s.bytes_per_triangle.Snapshot());
}

}  // namespace

std::string RenderMetrics(const MetricsView& view) {
  PrometheusWriter w;
  WriteCounters(w, *view.stats, view.cache);
  WriteGauges(w, view);
  WriteHistograms(w, *view.stats);
  return w.text();
}

}  // namespace cave
