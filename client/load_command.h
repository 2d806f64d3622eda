// `cave-client load`: many simulated game clients against one server (or a balancer),
// every chunk validated.
//
//   cave-client load --server HOST:PORT --clients N --duration S
//                    [--pattern walk|random|hotspot] [--seed S] [--radius R]
//                    [--json FILE] [--plot FILE.png]
//
// N connections (at most kMaxLoadClients), one thread each, each a LoadClient
// (load_client.h) with seed HashCombine(S, index). A progress line per second on
// stderr; at the end a report on stdout and, with --json, an object with at least
// clients, duration_s, requests, chunks, chunks_per_s, bytes_per_s (wire bytes),
// latency_ms.{first_chunk,region}.{p50,p90,p99,max}, errors (by kind),
// validation_failures, connections_held, reconnects. --plot draws region latency over
// time (latency_plot.h).
#pragma once

namespace cave {

// One thread per connection keeps the client simple; 1024 threads is the most a
// normal machine runs comfortably, and the server's default max_connections.
inline constexpr int kMaxLoadClients = 1024;
// An hour: a soak longer than that is several runs (and the samples stay bounded).
inline constexpr double kMaxLoadSeconds = 3600;

// Returns 0 on success, 2 for bad arguments, 1 if any chunk failed validation, a
// client never connected or ended the run without a connection, or an output could not
// be written.
int RunLoadCommand(int argc, char** argv, int first);

}  // namespace cave
