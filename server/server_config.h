// Every limit and knob of cave-server, with the reason for each default. The limits are
// announced to clients in WorldInfo.limits (protocol.proto, ServerLimits).
//
// Sources, later ones winning: these defaults, a config file (--config FILE), the
// command-line flags. The file holds `key = value` lines; `#` starts a comment; blank
// lines are ignored. Keys are the field names below. An unknown key, a malformed or
// out-of-range value, or a repeated key is an error naming the line.
//
// Thread safety: plain data; the functions are pure apart from LoadServerConfigFile's
// read.
#pragma once

#include <cstdint>
#include <string>

#include "common/base/expected.h"
#include "common/protocol/messages.h"

namespace cave {

struct ServerConfig {
  std::string host = "127.0.0.1";  // address to listen on
  uint32_t port = 7777;            // 0: any free port (the real one is printed)

  // Client frames are a Hello, a Cancel, a Ping or a RegionRequest whose held list
  // (about 20 bytes per chunk) is the only thing that grows: 64 KiB holds about 3000
  // held chunks, and a hostile client cannot make the server buffer more per connection
  // (on TCP and WebSocket alike: a longer frame is refused from its length field).
  uint32_t max_frame_bytes = 64 * 1024;
  // 4096 chunks = a 16 x 16 x 16 block of 16 m chunks (256 m across), far more than a
  // game client can see at once; at ~40 ms per chunk per core it bounds a single
  // request's cold work to minutes, not hours. Also the cap on the held list.
  uint32_t max_chunks_per_request = 4096;
  // A client walking through the cave overlaps a few requests (the new view before the
  // old one is cancelled); 8 leaves room for that and bounds per-connection state.
  uint32_t max_requests_in_flight = 8;
  // Chunks generating, queued for workers, or ready but not yet sent, per connection:
  // enough to keep every core busy for one client (64 > any worker count here), small
  // enough that one connection cannot monopolise the pool or hold much memory.
  uint32_t max_chunks_in_flight = 64;
  // Bytes queued for the socket before the server stops sending (and generating) for
  // that connection: about 100 average chunks, several round trips of a fast link, and
  // with max_connections a bound on memory (8 MiB x 1024 = 8 GiB worst case; typical
  // connections queue far less).
  uint64_t max_send_queue_bytes = 8ull << 20;
  // From accept to a complete Hello: a real client sends it at once; 5 s survives a
  // slow network and frees a slot taken by a silent connection quickly.
  uint32_t handshake_timeout_ms = 5000;
  // Longest wait for a complete frame while the server owes the connection nothing
  // (no open requests, nothing queued), and longest time for any one frame once its
  // first byte arrived (TCP and WebSocket frames alike), and longest time without write
  // progress: 60 s is longer than any sensible keep-alive interval.
  uint32_t idle_timeout_ms = 60000;
  // Each connection may hold max_send_queue_bytes plus max_chunks_in_flight chunks;
  // 1024 keeps that, and file descriptors, within a normal machine's budget. TCP and
  // WebSocket (/ws) connections count together: they cost the same (one socket, one
  // session), so one budget bounds both, whatever mix the clients use.
  uint32_t max_connections = 1024;
  // Encoded chunks kept for reuse (an average chunk is tens of kB: 256 MiB holds the
  // order of ten thousand, a few hundred metres of cave around the players).
  uint64_t cache_mb = 256;
  // Generation workers; 0 means std::thread::hardware_concurrency().
  uint32_t worker_threads = 0;
  // Threads running the network I/O (framing and protobuf only; generation never runs
  // on them). Two keep one slow handler from stalling every connection.
  uint32_t io_threads = 2;
  // On SIGINT/SIGTERM: how long to let sessions finish the chunks in flight before they
  // are closed anyway.
  uint32_t drain_timeout_ms = 3000;
  // After a fatal error or a Goodbye: how long to wait for the queue to flush and the
  // client to close before the socket is closed anyway.
  uint32_t close_timeout_ms = 2000;
};

// Sets one key from its text value; a failure ("unknown key 'x'", "bad value for port:
// ...") if the key is unknown or the value malformed or out of range. Used for both the
// file and the flags.
Status SetServerConfigValue(const std::string& key, const std::string& value, ServerConfig* config);

// Applies the `key = value` lines of `text` to *config. On failure returns "line N: ..."
// and leaves *config partly updated.
Status ParseServerConfigText(const std::string& text, ServerConfig* config);

// Reads and applies a config file; failure reasons start with the path ("FILE: line 3:
// ...", "FILE: cannot open"). Files above 1 MiB are rejected unread.
Status LoadServerConfigFile(const std::string& path, ServerConfig* config);

// The worker count with 0 resolved to the hardware concurrency (at least 1).
uint32_t WorkerThreads(const ServerConfig& config);

// The limits as announced in WorldInfo.
protocol::ServerLimits LimitsOf(const ServerConfig& config);

}  // namespace cave
