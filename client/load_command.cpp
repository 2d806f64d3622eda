#include "client/load_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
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
#include "client/render/png_writer.h"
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

}  // namespace

int RunLoadCommand(int argc, char** argv, int first) {
  CliArgs args;
  args.AddValue("server", "HOST:PORT of a cave-server or balancer (required)");
  args.AddValue("clients", "number of concurrent connections, 1..1024 (required)");
  args.AddValue("duration", "seconds to run, (0, 3600] (required)");
  args.AddValue("pattern", "how clients move: walk (default), random or hotspot");
  args.AddValue("seed", "seed of the clients' movements (1)");
  args.AddValue("radius", "radius in metres of the region around each client (24)");
  args.AddValue("encoding", "mesh encoding to ask for: meshopt (default) or raw");
  args.AddValue("json", "write the report as JSON");
  args.AddValue("plot", "draw region latency over time to a PNG file");
  args.AddSwitch("help", "show this help");
  if (const Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Usage(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client load --server HOST:PORT --clients N --duration S [FLAGS]\n%s",
                args.Help().c_str());
    return 0;
  }
  const auto server = args.Value("server");
  if (!server) return Usage("--server HOST:PORT is required");
  if (!args.Has("clients") || !args.Has("duration")) {
    return Usage("--clients N and --duration S are required");
  }
  LoadClientOptions base;
  const Expected<HostPort> address = ParseHostPort(*server);
  if (!address) return Usage(address.error());
  base.host = address->host;
  base.port = address->port;
  const Expected<int> clients_flag = args.GetInt("clients", 0);
  if (!clients_flag) return Usage(clients_flag.error());
  const int clients = *clients_flag;
  const Expected<double> duration_flag = args.GetDouble("duration", 0);
  if (!duration_flag) return Usage(duration_flag.error());
  const double duration = *duration_flag;
  const Expected<uint64_t> seed_flag = args.GetUint64("seed", 1);
  if (!seed_flag) return Usage(seed_flag.error());
  const uint64_t seed = *seed_flag;
  const Expected<double> radius_flag = args.GetDouble("radius", 24);
  if (!radius_flag) return Usage(radius_flag.error());
  base.radius = *radius_flag;
  const Expected<MeshEncoding> encoding_flag = args.GetEncoding("encoding", MeshEncoding::kMeshopt);
  if (!encoding_flag) return Usage(encoding_flag.error());
  base.encoding = *encoding_flag;
  if (clients < 1 || clients > kMaxLoadClients) return Usage("--clients must be in 1..1024");
  if (!(duration > 0 && duration <= kMaxLoadSeconds)) {
    return Usage("--duration must be in (0, 3600]");
  }
  if (!(base.radius > 0 && base.radius <= 256)) return Usage("--radius must be in (0, 256]");
  const std::string pattern_name = args.Value("pattern").value_or("walk");
  const std::optional<MovePatternKind> pattern = ParseMovePattern(pattern_name);
  if (!pattern) return Usage("--pattern must be walk, random or hotspot");
  base.pattern = *pattern;

  LoadCounters counters;
  std::vector<LoadClientResult> results(static_cast<size_t>(clients));
  std::vector<std::thread> threads;
  base.start = Clock::now();
  base.deadline = base.start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(duration));
  std::fprintf(stderr, "load: %d clients, %s, %.0f s against %s\n", clients,
               MovePatternName(*pattern), duration, server->c_str());
  for (int i = 0; i < clients; ++i) {
    LoadClientOptions o = base;
    o.seed = HashCombine(seed, static_cast<uint64_t>(i));
    try {
      threads.emplace_back([o, &counters, &results, i] {
        results[static_cast<size_t>(i)] = LoadClient(o, &counters).Run();
      });
    } catch (const std::system_error& e) {
      // The clients not started count as never connected (and fail the run).
      std::fprintf(stderr, "cave-client load: cannot start client %d: %s\n", i, e.what());
      break;
    }
  }
  // Progress once a second until the deadline; the clients stop by themselves.
  uint64_t last_chunks = 0, last_bytes = 0;
  auto tick = base.start;
  while (tick < base.deadline) {
    tick = std::min(base.deadline, tick + std::chrono::seconds(1));
    std::this_thread::sleep_until(tick);
    const double dt = std::chrono::duration<double>(Clock::now() - base.start).count();
    const uint64_t chunks = counters.chunks.load(), bytes = counters.wire_bytes.load();
    std::fprintf(stderr,
                 "[%6.1f s] connections %llu/%d  requests %llu  chunks %llu (%llu/s)  %.2f MB/s"
                 "  errors %llu  validation failures %llu\n",
                 dt, static_cast<unsigned long long>(counters.connected.load()), clients,
                 static_cast<unsigned long long>(counters.requests.load()),
                 static_cast<unsigned long long>(chunks),
                 static_cast<unsigned long long>(chunks - last_chunks),
                 static_cast<double>(bytes - last_bytes) / 1e6,
                 static_cast<unsigned long long>(counters.errors.load()),
                 static_cast<unsigned long long>(counters.validation_failures.load()));
    last_chunks = chunks;
    last_bytes = bytes;
  }
  for (std::thread& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - base.start).count();

  std::vector<LatencySample> first_chunk, region;
  std::map<std::string, uint64_t> errors;
  std::vector<std::string> messages;
  int held = 0, never = 0;
  for (const LoadClientResult& r : results) {
    first_chunk.insert(first_chunk.end(), r.first_chunk.begin(), r.first_chunk.end());
    region.insert(region.end(), r.region.begin(), r.region.end());
    for (const auto& [kind, n] : r.errors) errors[kind] += n;
    for (const std::string& m : r.first_messages) {
      if (messages.size() < 10) messages.push_back(m);
    }
    held += r.connected_at_end;
    never += !r.ever_connected;
  }
  const Summary fc = Summarise(first_chunk), rg = Summarise(region);
  const uint64_t chunks = counters.chunks.load(), wire = counters.wire_bytes.load();
  const uint64_t validation = counters.validation_failures.load();
  const double per_triangle = counters.triangles.load() > 0
                                  ? static_cast<double>(counters.mesh_bytes.load()) /
                                        static_cast<double>(counters.triangles.load())
                                  : 0.0;
  const double decode_s = static_cast<double>(counters.decode_ns.load()) / 1e9;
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
      clients, MovePatternName(*pattern), seconds, held, never,
      static_cast<unsigned long long>(counters.reconnects.load()),
      static_cast<unsigned long long>(counters.requests.load()),
      static_cast<unsigned long long>(counters.completed.load()),
      static_cast<unsigned long long>(counters.cancelled.load()),
      static_cast<unsigned long long>(counters.failed.load()),
      static_cast<unsigned long long>(counters.abandoned.load()),
      static_cast<unsigned long long>(counters.cancels.load()),
      static_cast<unsigned long long>(chunks), static_cast<double>(chunks) / seconds,
      static_cast<unsigned long long>(counters.chunks_skipped.load()),
      static_cast<double>(wire) / seconds / 1e6, MeshEncodingName(base.encoding), per_triangle,
      DecodeRate(counters.canonical_bytes.load(), decode_s),
      1e6 * decode_s / std::max<double>(1, chunks), fc.p.p50, fc.p.p90, fc.p.p99, fc.p.max,
      fc.count, rg.p.p50, rg.p.p90, rg.p.p99, rg.p.max, rg.count,
      static_cast<unsigned long long>(validation));
  for (const auto& [kind, n] : errors) {
    std::printf("  errors %s: %llu\n", kind.c_str(), static_cast<unsigned long long>(n));
  }
  for (const std::string& m : messages) std::printf("  e.g. %s\n", m.c_str());
  std::fflush(stdout);

  int status = validation > 0 || held < clients || never > 0 ? 1 : 0;
  if (auto path = args.Value("json")) {
    nlohmann::ordered_json j;
    j["ok"] = status == 0;
    j["server"] = *server;
    j["pattern"] = MovePatternName(*pattern);
    j["seed"] = seed;
    j["radius_m"] = base.radius;
    j["clients"] = clients;
    j["duration_s"] = seconds;
    j["requests"] = counters.requests.load();
    j["requests_completed"] = counters.completed.load();
    j["requests_cancelled"] = counters.cancelled.load();
    j["requests_failed"] = counters.failed.load();
    // Open when the run ended, or on a connection that dropped.
    j["requests_abandoned"] = counters.abandoned.load();
    j["cancels_sent"] = counters.cancels.load();
    j["chunks"] = chunks;
    j["chunks_skipped"] = counters.chunks_skipped.load();
    j["chunks_per_s"] = static_cast<double>(chunks) / seconds;
    j["bytes"] = wire;
    j["mesh_bytes"] = counters.mesh_bytes.load();
    j["encoding"] = MeshEncodingName(base.encoding);
    j["triangles"] = counters.triangles.load();
    j["bytes_per_triangle"] = per_triangle;
    j["decode_seconds"] = decode_s;
    j["decode_mb_per_s"] = DecodeRate(counters.canonical_bytes.load(), decode_s);
    j["bytes_per_s"] = static_cast<double>(wire) / seconds;
    j["latency_ms"] = {{"first_chunk", ToJson(fc)}, {"region", ToJson(rg)}};
    j["errors"] = errors;
    j["validation_failures"] = validation;
    j["connections_held"] = held;
    j["never_connected"] = never;
    j["reconnects"] = counters.reconnects.load();
    std::ofstream f(*path);
    f << j.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "cave-client load: cannot write %s\n", path->c_str());
      status = 1;
    }
  }
  if (auto path = args.Value("plot")) {
    const std::string title = std::to_string(clients) + " clients, " + MovePatternName(*pattern);
    if (const Status written = WritePng(PlotLatency(region, rg.p, seconds, title), *path);
        !written) {
      std::fprintf(stderr, "cave-client load: %s\n", written.error().c_str());
      status = 1;
    }
  }
  return status;
}

}  // namespace cave
