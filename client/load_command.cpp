#include "client/load_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/chunk_check.h"
#include "client/cli_args.h"
#include "client/latency_plot.h"
#include "client/load_client.h"
#include "client/net/stream_client.h"
#include "client/region_arg.h"
#include "client/region_output.h"
#include "client/render/png_writer.h"
#include "client/view_region.h"
#include "common/noise/prng.h"

namespace cave {
namespace {

using Clock = std::chrono::steady_clock;

int Usage(const std::string& message) {
  std::fprintf(stderr, "cave-client load: %s\n", message.c_str());
  return 2;
}

// Nearest-rank percentile (q in [0, 1]) of sorted values; 0 for none.
double Percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1];
}

struct Summary {
  LatencyPercentiles p;
  size_t count = 0;
};

Summary Summarise(const std::vector<LatencySample>& samples) {
  std::vector<double> ms;
  ms.reserve(samples.size());
  for (const LatencySample& s : samples) ms.push_back(s.ms);
  std::sort(ms.begin(), ms.end());
  return {
      {Percentile(ms, 0.5), Percentile(ms, 0.9), Percentile(ms, 0.99), ms.empty() ? 0 : ms.back()},
      ms.size()};
}

nlohmann::ordered_json ToJson(const Summary& s) {
  return {
      {"count", s.count}, {"p50", s.p.p50}, {"p90", s.p.p90}, {"p99", s.p.p99}, {"max", s.p.max}};
}

struct LoadOptions {
  std::string server;      // as given, HOST:PORT
  LoadClientOptions base;  // what every client shares (host, port, radius, encoding, pattern)
  int clients = 0;
  double duration = 0;
  uint64_t seed = 1;
  std::optional<std::string> json, plot;
};

// The options of argv[first..argc), or std::nullopt when --help was asked for (and
// printed); fails with the reason for bad arguments.
Expected<std::optional<LoadOptions>> ParseOptions(int argc, char** argv, int first) {
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server or balancer (required)");
  args.AddValue("clients", "number of concurrent connections, 1..1024 (required)");
  args.AddValue("duration", "seconds to run, (0, 3600] (required)");
  args.AddValue("pattern", "how clients move: walk (default), random or hotspot");
  args.AddValue("seed", "seed of the clients' movements (1)");
  args.AddValue("radius", "radius in metres of the region around each client (24)");
  AddLodPolicyFlag(&args);
  args.AddValue("encoding", "mesh encoding to ask for: meshopt (default) or raw");
  args.AddValue("json", "write the report as JSON");
  args.AddValue("plot", "draw region latency over time to a PNG file");
  args.AddSwitch("help", "show this help");
  if (Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Unexpected(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client load --server HOST:PORT --clients N --duration S [FLAGS]\n%s",
                args.Help().c_str());
    return std::optional<LoadOptions>();
  }
  LoadOptions o;
  const auto server = args.Value("server");
  if (!server) return Unexpected("--server HOST:PORT is required");
  o.server = *server;
  if (!args.Has("clients") || !args.Has("duration")) {
    return Unexpected("--clients N and --duration S are required");
  }
  LoadClientOptions& base = o.base;
  const Expected<HostPort> address = ParseHostPort(*server);
  if (!address) return Unexpected(address.error());
  base.host = address->host;
  base.port = address->port;
  for (const Status& read :
       {Assign(args.GetInt("clients", 0), &o.clients),
        Assign(args.GetDouble("duration", 0), &o.duration),
        Assign(args.GetUint64("seed", 1), &o.seed),
        Assign(args.GetDouble("radius", 24), &base.radius),
        Assign(args.GetEncoding("encoding", MeshEncoding::kMeshopt), &base.encoding)}) {
    if (!read) return Unexpected(read.error());
  }
  if (o.clients < 1 || o.clients > kMaxLoadClients) {
    return Unexpected("--clients must be in 1..1024");
  }
  if (!(o.duration > 0 && o.duration <= kMaxLoadSeconds)) {
    return Unexpected("--duration must be in (0, 3600]");
  }
  Expected<std::optional<std::vector<double>>> lod = ReadLodPolicyFlag(args);
  if (!lod) return Unexpected(lod.error());
  base.lod = *std::move(lod);
  // A cover reaches far at little cost (coarse chunks): its radius may be the world's.
  const double max_radius = base.lod ? kMaxLodViewRadius : 256;
  if (!(base.radius > 0 && base.radius <= max_radius)) {
    return Unexpected("--radius must be in (0, " + std::to_string(static_cast<int>(max_radius)) +
                      "]");
  }
  const std::optional<MovePatternKind> pattern =
      ParseMovePattern(args.Value("pattern").value_or("walk"));
  if (!pattern) return Unexpected("--pattern must be walk, random or hotspot");
  base.pattern = *pattern;
  o.json = args.Value("json");
  o.plot = args.Value("plot");
  return std::optional<LoadOptions>(std::move(o));
}

// Runs o.clients clients, one thread each, until o.base.deadline, with a progress line a
// second on stderr. A client whose thread cannot start leaves a default result (never
// connected, which fails the run).
std::vector<LoadClientResult> RunClients(const LoadOptions& o, LoadCounters* counters) {
  std::vector<LoadClientResult> results(static_cast<size_t>(o.clients));
  std::vector<std::thread> threads;
  for (int i = 0; i < o.clients; ++i) {
    LoadClientOptions client = o.base;
    client.seed = HashCombine(o.seed, static_cast<uint64_t>(i));
    try {
      threads.emplace_back([client, counters, &results, i] {
        results[static_cast<size_t>(i)] = LoadClient(client, counters).Run();
      });
    } catch (const std::system_error& e) {
      std::fprintf(stderr, "cave-client load: cannot start client %d: %s\n", i, e.what());
      break;
    }
  }
  // Progress once a second until the deadline; the clients stop by themselves.
  uint64_t last_chunks = 0, last_bytes = 0;
  auto tick = o.base.start;
  while (tick < o.base.deadline) {
    tick = std::min(o.base.deadline, tick + std::chrono::seconds(1));
    std::this_thread::sleep_until(tick);
    const double dt = std::chrono::duration<double>(Clock::now() - o.base.start).count();
    const uint64_t chunks = counters->chunks.load(), bytes = counters->wire_bytes.load();
    std::fprintf(stderr,
                 "[%6.1f s] connections %llu/%d  requests %llu  chunks %llu (%llu/s)  %.2f MB/s"
                 "  errors %llu  validation failures %llu\n",
                 dt, static_cast<unsigned long long>(counters->connected.load()), o.clients,
                 static_cast<unsigned long long>(counters->requests.load()),
                 static_cast<unsigned long long>(chunks),
                 static_cast<unsigned long long>(chunks - last_chunks),
                 static_cast<double>(bytes - last_bytes) / 1e6,
                 static_cast<unsigned long long>(counters->errors.load()),
                 static_cast<unsigned long long>(counters->validation_failures.load()));
    last_chunks = chunks;
    last_bytes = bytes;
  }
  for (std::thread& t : threads) t.join();
  return results;
}

// The run as a whole: the clients' results merged, with the counters' totals.
struct LoadReport {
  double seconds = 0;
  std::vector<LatencySample> first_chunk, region;
  Summary first_chunk_ms, region_ms;
  std::map<std::string, uint64_t> errors;  // by kind
  std::vector<std::string> messages;       // the first few error messages
  int held = 0, never = 0;                 // connections held at the end, never connected
  uint64_t chunks = 0, wire_bytes = 0, validation_failures = 0;
  double bytes_per_triangle = 0, decode_seconds = 0, decode_mb_per_s = 0;
};

LoadReport Aggregate(const std::vector<LoadClientResult>& results, const LoadCounters& counters,
                     double seconds) {
  LoadReport r;
  r.seconds = seconds;
  for (const LoadClientResult& c : results) {
    r.first_chunk.insert(r.first_chunk.end(), c.first_chunk.begin(), c.first_chunk.end());
    r.region.insert(r.region.end(), c.region.begin(), c.region.end());
    for (const auto& [kind, n] : c.errors) r.errors[kind] += n;
    for (const std::string& m : c.first_messages) {
      if (r.messages.size() < 10) r.messages.push_back(m);
    }
    r.held += c.connected_at_end;
    r.never += !c.ever_connected;
  }
  r.first_chunk_ms = Summarise(r.first_chunk);
  r.region_ms = Summarise(r.region);
  r.chunks = counters.chunks.load();
  r.wire_bytes = counters.wire_bytes.load();
  r.validation_failures = counters.validation_failures.load();
  const uint64_t triangles = counters.triangles.load();
  r.bytes_per_triangle = triangles > 0 ? static_cast<double>(counters.mesh_bytes.load()) /
                                             static_cast<double>(triangles)
                                       : 0.0;
  r.decode_seconds = static_cast<double>(counters.decode_ns.load()) / 1e9;
  r.decode_mb_per_s = DecodeRate(counters.canonical_bytes.load(), r.decode_seconds);
  return r;
}

void PrintReport(const LoadOptions& o, const LoadCounters& counters, const LoadReport& r) {
  const Summary &fc = r.first_chunk_ms, &rg = r.region_ms;
  std::printf(
      "load: %d clients, pattern %s, %.1f s\n"
      "  connections held at the end: %d (never connected: %d, reconnects %llu)\n"
      "  requests %llu (completed %llu, cancelled %llu, failed %llu, open at the end or "
      "dropped %llu; cancels sent %llu)\n"
      "  chunks %llu (%.1f/s), skipped as held %llu, %.2f MB/s on the wire\n"
      "  wire: %s, %.2f mesh bytes/triangle, decoded at %.0f MB/s of canonical bytes "
      "(%.1f us/chunk)\n"
      "  first chunk ms: p50 %.1f  p90 %.1f  p99 %.1f  max %.1f  (%zu)\n"
      "  region ms:      p50 %.1f  p90 %.1f  p99 %.1f  max %.1f  (%zu)\n"
      "  validation failures: %llu\n",
      o.clients, MovePatternName(o.base.pattern), r.seconds, r.held, r.never,
      static_cast<unsigned long long>(counters.reconnects.load()),
      static_cast<unsigned long long>(counters.requests.load()),
      static_cast<unsigned long long>(counters.completed.load()),
      static_cast<unsigned long long>(counters.cancelled.load()),
      static_cast<unsigned long long>(counters.failed.load()),
      static_cast<unsigned long long>(counters.abandoned.load()),
      static_cast<unsigned long long>(counters.cancels.load()),
      static_cast<unsigned long long>(r.chunks), static_cast<double>(r.chunks) / r.seconds,
      static_cast<unsigned long long>(counters.chunks_skipped.load()),
      static_cast<double>(r.wire_bytes) / r.seconds / 1e6, MeshEncodingName(o.base.encoding),
      r.bytes_per_triangle, r.decode_mb_per_s,
      1e6 * r.decode_seconds / std::max<double>(1, static_cast<double>(r.chunks)), fc.p.p50,
      fc.p.p90, fc.p.p99, fc.p.max, fc.count, rg.p.p50, rg.p.p90, rg.p.p99, rg.p.max, rg.count,
      static_cast<unsigned long long>(r.validation_failures));
  for (const auto& [kind, n] : r.errors) {
    std::printf("  errors %s: %llu\n", kind.c_str(), static_cast<unsigned long long>(n));
  }
  for (const std::string& m : r.messages) std::printf("  e.g. %s\n", m.c_str());
  std::fflush(stdout);
}

// The --json report (load_command.h lists the fields callers rely on).
nlohmann::ordered_json ReportJson(const LoadOptions& o, const LoadCounters& counters,
                                  const LoadReport& r, bool ok) {
  nlohmann::ordered_json j;
  j["ok"] = ok;
  j["server"] = o.server;
  j["pattern"] = MovePatternName(o.base.pattern);
  j["seed"] = o.seed;
  j["radius_m"] = o.base.radius;
  if (o.base.lod) j["lod_level_start"] = *o.base.lod;
  j["clients"] = o.clients;
  j["duration_s"] = r.seconds;
  j["requests"] = counters.requests.load();
  j["requests_completed"] = counters.completed.load();
  j["requests_cancelled"] = counters.cancelled.load();
  j["requests_failed"] = counters.failed.load();
  // Open when the run ended, or on a connection that dropped.
  j["requests_abandoned"] = counters.abandoned.load();
  j["cancels_sent"] = counters.cancels.load();
  j["chunks"] = r.chunks;
  j["chunks_skipped"] = counters.chunks_skipped.load();
  j["chunks_per_s"] = static_cast<double>(r.chunks) / r.seconds;
  j["bytes"] = r.wire_bytes;
  j["mesh_bytes"] = counters.mesh_bytes.load();
  j["encoding"] = MeshEncodingName(o.base.encoding);
  j["triangles"] = counters.triangles.load();
  j["bytes_per_triangle"] = r.bytes_per_triangle;
  j["decode_seconds"] = r.decode_seconds;
  j["decode_mb_per_s"] = r.decode_mb_per_s;
  j["bytes_per_s"] = static_cast<double>(r.wire_bytes) / r.seconds;
  j["latency_ms"] = {{"first_chunk", ToJson(r.first_chunk_ms)}, {"region", ToJson(r.region_ms)}};
  j["errors"] = r.errors;
  j["validation_failures"] = r.validation_failures;
  j["connections_held"] = r.held;
  j["never_connected"] = r.never;
  j["reconnects"] = counters.reconnects.load();
  return j;
}

}  // namespace

int RunLoadCommand(int argc, char** argv, int first) {
  Expected<std::optional<LoadOptions>> parsed = ParseOptions(argc, argv, first);
  if (!parsed) return Usage(parsed.error());
  if (!*parsed) return 0;  // --help
  LoadOptions& o = **parsed;
  o.base.start = Clock::now();
  o.base.deadline = o.base.start + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(o.duration));
  std::fprintf(stderr, "load: %d clients, %s, %.0f s against %s\n", o.clients,
               MovePatternName(o.base.pattern), o.duration, o.server.c_str());
  LoadCounters counters;
  const std::vector<LoadClientResult> results = RunClients(o, &counters);
  const double seconds = std::chrono::duration<double>(Clock::now() - o.base.start).count();
  const LoadReport report = Aggregate(results, counters, seconds);
  PrintReport(o, counters, report);

  int status =
      report.validation_failures > 0 || report.held < o.clients || report.never > 0 ? 1 : 0;
  if (o.json) {
    if (Status written = WriteJsonFile(*o.json, ReportJson(o, counters, report, status == 0));
        !written) {
      std::fprintf(stderr, "cave-client load: %s\n", written.error().c_str());
      status = 1;
    }
  }
  if (o.plot) {
    const std::string title =
        std::to_string(o.clients) + " clients, " + MovePatternName(o.base.pattern);
    if (Status written =
            WritePng(PlotLatency(report.region, report.region_ms.p, seconds, title), *o.plot);
        !written) {
      std::fprintf(stderr, "cave-client load: %s\n", written.error().c_str());
      status = 1;
    }
  }
  return status;
}

}  // namespace cave
