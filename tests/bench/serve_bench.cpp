// Warm-cache serving throughput: READERS connections that only read frames (no protobuf
// parse, no decoding, no checks), each keeping DEPTH requests of the spawn sphere open,
// against a running cave-server. Reports chunk frames per second, MB/s of chunk frames,
// and, with --server-pid, the CPU time the server and the readers spent per chunk, to
// say which side is the bottleneck. Run (after starting cave-server):
//   build/release/bin/serve_bench --server 127.0.0.1:7777 --server-pid PID
//       [--readers 8] [--seconds 5] [--encoding meshopt|raw] [--radius 24] [--depth 4]
// The cache is warmed by one full request before the clock starts. Bounded: the run
// stops after --seconds (at most 60).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/chunk/chunk_codec.h"
#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"

namespace cave {
namespace {

namespace p = protocol;
using Clock = std::chrono::steady_clock;

// ServerMessage's first payload byte: field number << 3 | length-delimited.
constexpr uint8_t kChunkTag = (2 << 3) | 2, kCompleteTag = (3 << 3) | 2;

struct Options {
  std::string host = "127.0.0.1";
  int port = 7777;
  int readers = 8, depth = 4, server_pid = 0;
  double seconds = 5, radius = 24;
  MeshEncoding encoding = MeshEncoding::kMeshopt;
};

int Connect(const Options& o) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(o.port));
  inet_pton(AF_INET, o.host.c_str(), &a.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    std::perror("serve_bench: connect");
    std::exit(1);
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

void SendMessage(int fd, const p::ClientMessage& m) {
  std::string frame;
  AppendFrame(SerializeClientMessage(m), &frame);
  for (size_t off = 0; off < frame.size();) {
    const ssize_t n = send(fd, frame.data() + off, frame.size() - off, MSG_NOSIGNAL);
    if (n <= 0) {
      std::perror("serve_bench: send");
      std::exit(1);
    }
    off += static_cast<size_t>(n);
  }
}

p::RegionRequest Request(uint32_t id, const glm::dvec3& centre, double radius) {
  p::RegionRequest r;
  r.request_id = id;
  r.kind = p::RegionRequest::Kind::kSphere;
  r.centre = centre;
  r.radius = radius;
  return r;
}

// Reads whole messages (for the handshake and the warm-up only).
class MessageReader {
 public:
  explicit MessageReader(int fd) : fd_(fd), decoder_(64 << 20) {}
  p::ServerMessage Next() {
    std::string payload;
    for (;;) {
      if (decoder_.Next(&payload) == FrameDecoder::Status::kFrame) {
        auto m = ParseServerMessage(payload);
        if (!m) {
          std::fprintf(stderr, "serve_bench: %s\n", m.error().c_str());
          std::exit(1);
        }
        return *m;
      }
      char buf[65536];
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        std::fprintf(stderr, "serve_bench: the server closed the connection\n");
        std::exit(1);
      }
      decoder_.Feed(buf, static_cast<size_t>(n));
    }
  }

 private:
  int fd_;
  FrameDecoder decoder_;
};

p::Hello HelloFor(const Options& o) {
  p::Hello h{p::kProtocolVersion, "serve_bench"};
  if (o.encoding != MeshEncoding::kRaw) h.encodings = {o.encoding};
  return h;
}

struct ReaderResult {
  uint64_t chunks = 0, chunk_bytes = 0, completes = 0;
};

// Counts frames by their first payload byte, skipping their bodies in place.
void RunReader(const Options& o, const glm::dvec3& spawn, Clock::time_point start,
               Clock::time_point stop, ReaderResult* out) {
  const int fd = Connect(o);
  SendMessage(fd, HelloFor(o));
  {
    MessageReader r(fd);
    if (!std::holds_alternative<p::WorldInfo>(r.Next())) std::exit(1);
  }
  while (Clock::now() < start) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  uint32_t next_id = 1;
  for (int i = 0; i < o.depth; ++i) SendMessage(fd, Request(next_id++, spawn, o.radius));
  std::vector<char> buf(1 << 18);
  uint64_t skip = 0;      // payload bytes of the current frame still to skip
  uint64_t length = 0;    // the current frame's length, while reading its prefix
  int shift = 0;          // prefix bits read so far
  bool in_prefix = true;  // reading a length prefix (else the payload)
  bool first = false;     // the next payload byte is the frame's first
  while (Clock::now() < stop) {
    const ssize_t n = recv(fd, buf.data(), buf.size(), 0);
    if (n <= 0) break;
    for (size_t i = 0; i < static_cast<size_t>(n);) {
      if (in_prefix) {
        const auto b = static_cast<uint8_t>(buf[i++]);
        length |= uint64_t{b & 0x7fu} << shift;
        shift += 7;
        if (b & 0x80) continue;
        in_prefix = length == 0;  // (the server sends no empty frames)
        first = length > 0;
        skip = length;
        length = in_prefix ? 0 : length;
        shift = 0;
        continue;
      }
      if (first) {
        first = false;
        const auto tag = static_cast<uint8_t>(buf[i]);
        if (tag == kChunkTag) {
          ++out->chunks;
          out->chunk_bytes += length;
        } else if (tag == kCompleteTag) {
          ++out->completes;
          SendMessage(fd, Request(next_id++, spawn, o.radius));
        }
      }
      const uint64_t take = std::min<uint64_t>(skip, static_cast<uint64_t>(n) - i);
      i += take;
      skip -= take;
      if (skip == 0) {
        in_prefix = true;
        length = 0;
      }
    }
  }
  close(fd);
}

double ProcessCpuSeconds(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t close_paren = all.rfind(')');
  if (close_paren == std::string::npos) return 0;
  std::istringstream rest(all.substr(close_paren + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) stime = std::atof(field.c_str());
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double SelfCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

bool Parse(int argc, char** argv, Options* o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--server") {
      const size_t colon = value.rfind(':');
      if (colon == std::string::npos) return false;
      o->host = value.substr(0, colon);
      o->port = std::atoi(value.c_str() + colon + 1);
    } else if (flag == "--readers") {
      o->readers = std::atoi(value.c_str());
    } else if (flag == "--depth") {
      o->depth = std::atoi(value.c_str());
    } else if (flag == "--seconds") {
      o->seconds = std::atof(value.c_str());
    } else if (flag == "--radius") {
      o->radius = std::atof(value.c_str());
    } else if (flag == "--server-pid") {
      o->server_pid = std::atoi(value.c_str());
    } else if (flag == "--encoding") {
      const auto e = MeshEncodingFromName(value);
      if (!e) return false;
      o->encoding = *e;
    } else {
      return false;
    }
  }
  return argc % 2 == 1 && o->readers >= 1 && o->readers <= 64 && o->depth >= 1 && o->seconds > 0 &&
         o->seconds <= 60;
}

int Main(int argc, char** argv) {
  Options o;
  if (!Parse(argc, argv, &o)) {
    std::fprintf(stderr,
                 "usage: serve_bench --server HOST:PORT [--server-pid PID] [--readers N]\n"
                 "       [--depth N] [--seconds S] [--radius M] [--encoding raw|meshopt]\n");
    return 2;
  }
  // Handshake and warm-up: one request of the region, read to its RegionComplete.
  const int fd = Connect(o);
  SendMessage(fd, HelloFor(o));
  MessageReader reader(fd);
  const p::ServerMessage first = reader.Next();
  const auto* info = std::get_if<p::WorldInfo>(&first);
  if (!info) return 1;
  SendMessage(fd, Request(1, info->spawn, o.radius));
  uint64_t region_chunks = 0, region_bytes = 0;
  for (;;) {
    const p::ServerMessage m = reader.Next();
    if (const auto* c = std::get_if<p::ChunkData>(&m)) {
      ++region_chunks;
      region_bytes += c->mesh.size();
    }
    if (std::holds_alternative<p::RegionComplete>(m)) break;
    if (const auto* e = std::get_if<p::Error>(&m)) {
      std::fprintf(stderr, "serve_bench: server error: %s\n", e->message.c_str());
      return 1;
    }
  }
  close(fd);
  std::printf("region: sphere of %.1f m at spawn, %llu chunks, %.1f kB of %s meshes\n", o.radius,
              static_cast<unsigned long long>(region_chunks), region_bytes / 1e3,
              MeshEncodingName(o.encoding));

  const auto start = Clock::now() + std::chrono::milliseconds(300);
  const auto stop =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  std::vector<ReaderResult> results(static_cast<size_t>(o.readers));
  std::vector<std::thread> threads;
  for (int i = 0; i < o.readers; ++i) {
    threads.emplace_back(RunReader, std::cref(o), info->spawn, start, stop, &results[i]);
  }
  while (Clock::now() < start) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const double server0 = o.server_pid ? ProcessCpuSeconds(o.server_pid) : 0;
  const double self0 = SelfCpuSeconds();
  for (std::thread& t : threads) t.join();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const double server_cpu = o.server_pid ? ProcessCpuSeconds(o.server_pid) - server0 : 0;
  const double reader_cpu = SelfCpuSeconds() - self0;
  ReaderResult total;
  for (const ReaderResult& r : results) {
    total.chunks += r.chunks;
    total.chunk_bytes += r.chunk_bytes;
    total.completes += r.completes;
  }
  const double chunks = static_cast<double>(total.chunks);
  std::printf("%d readers x %d requests deep, %.2f s: %llu chunk frames, %llu regions\n", o.readers,
              o.depth, wall, static_cast<unsigned long long>(total.chunks),
              static_cast<unsigned long long>(total.completes));
  std::printf("  %.0f chunks/s, %.1f MB/s of chunk frames (%.0f B/frame)\n", chunks / wall,
              static_cast<double>(total.chunk_bytes) / wall / 1e6,
              static_cast<double>(total.chunk_bytes) / std::max(1.0, chunks));
  std::printf("  readers: %.2f CPU s (%.2f cores), %.2f us/chunk\n", reader_cpu, reader_cpu / wall,
              1e6 * reader_cpu / std::max(1.0, chunks));
  if (o.server_pid) {
    std::printf("  server:  %.2f CPU s (%.2f cores), %.2f us/chunk\n", server_cpu,
                server_cpu / wall, 1e6 * server_cpu / std::max(1.0, chunks));
  }
  return 0;
}

}  // namespace
}  // namespace cave

int main(int argc, char** argv) {
  return cave::Main(argc, argv);
}
