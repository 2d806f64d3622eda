// The connection-lifecycle chaos test: kConnections raw-protobuf clients for a bounded
// time, each connection a random interleaving (from a printed seed) of Hello, requests
// (cold and warm, box and sphere, with held lists, fresh, reused and zero ids), Cancel
// (immediately, late, twice, unknown ids), Ping, slow reading, and an ending: a normal
// close, a half-close then reading to the end, an abortive close (RST), a close in the
// middle of a frame, or silence until the server's idle timeout.
//
// While it runs every frame the server sends must parse and belong to this connection.
// Afterwards the server process must be left clean: no socket in CLOSE-WAIT, open
// descriptors back to the baseline, CPU idle within one idle timeout, RSS within the
// budgets of the chunk and brick caches plus a per-connection bound, and a normal fetch
// still valid.
//
// CAVE_CHAOS_SEED replays a run; CAVE_CHAOS_SECONDS changes its length.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/world/world_field.h"
#include "tests/lifecycle/lifecycle_fixture.h"
#include "tests/lifecycle/process_probe.h"

namespace cave::test {
namespace {

constexpr int kConnections = 32;
constexpr int kDefaultSeconds = 12;
constexpr uint64_t kCacheMb = 32;
// A small send queue, so that slow readers meet the server's backpressure at once.
constexpr uint64_t kSendQueueBytes = 256 * 1024;
// Stated bound on what one connection may hold at its peak: its send queue, its read
// buffer and frame decoder (max_frame_bytes 64 KiB), the request handler's state and
// the kernel-side bookkeeping counted in RSS, rounded up.
constexpr uint64_t kPerConnectionBytes = 1ull << 20;

uint64_t EnvOr(const char* name, uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// What all connections count, for the figures.
struct Tally {
  std::atomic<uint64_t> connections{0}, operations{0}, messages{0}, chunks{0}, errors{0};
  std::atomic<uint64_t> closed_by_server{0};
  std::mutex mutex;
  std::vector<std::string> failures;  // protocol violations seen by the clients

  void Fail(const std::string& why) {
    std::lock_guard lock(mutex);
    if (failures.size() < 20) failures.push_back(why);
  }
};

class ChaosClient {
 public:
  ChaosClient(uint16_t port, const pb::WorldInfo& info, uint64_t seed, Tally* tally)
      : port_(port), info_(info), rng_(seed), tally_(tally) {}

  void Run(Clock::time_point deadline) {
    while (Clock::now() < deadline) OneConnection();
  }

 private:
  uint64_t Below(uint64_t n) { return rng_() % n; }
  bool Chance(int percent) { return Below(100) < static_cast<uint64_t>(percent); }
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  }

  void OneConnection() {
    RawConnection c;
    std::string error;
    if (!c.Connect(port_, &error)) {
      tally_->Fail("connect: " + error);
      std::this_thread::sleep_for(milliseconds(50));
      return;
    }
    ++tally_->connections;
    open_.clear();
    sent_ids_.clear();
    pings_.clear();
    if (!Chance(4)) Send(c, HelloMessage(Chance(3) ? std::string(80, 'x') : "chaos"));
    const int ops = 1 + static_cast<int>(Below(10));
    for (int i = 0; i < ops && c.connected(); ++i) {
      ++tally_->operations;
      switch (Below(8)) {
        case 0:
        case 1:
        case 2:
          Request(c);
          break;
        case 3:
          CancelSomething(c);
          break;
        case 4:
          Send(c, PingMessage(Remember()));
          break;
        case 5:
          std::this_thread::sleep_for(milliseconds(Below(400)));  // a slow reader
          break;
        default:
          Read(c, milliseconds(Below(300)));
      }
    }
    End(c);
  }

  uint64_t Remember() {
    const uint64_t nonce = rng_();
    pings_.insert(nonce);
    return nonce;
  }

  void Send(RawConnection& c, const pb::ClientMessage& m) { Send(c, RawConnection::Frame(m)); }
  void Send(RawConnection& c, const std::string& bytes) {
    // A failed send is legitimate (the server closed after a fatal error, or we are
    // congested): the connection ends.
    if (!c.SendBytes(bytes, milliseconds(2000))) c.Close();
  }

  pb::ClientMessage RandomRegion(uint32_t id) {
    const glm::dvec3 spawn = ToVec(info_.spawn());
    const glm::dvec3 lo = ToVec(info_.bounds_min()), hi = ToVec(info_.bounds_max());
    const double chunk = info_.voxel_size() * info_.chunk_size();
    pb::ClientMessage m;
    if (Chance(50)) {
      // Warm: around spawn, where every client asks, so the cache serves it.
      const glm::dvec3 c = spawn + glm::dvec3(Uniform(-8, 8), Uniform(-8, 8), Uniform(-8, 8));
      m = Chance(50) ? SphereMessage(id, c, Uniform(0, 20)) : BoxMessage(id, c - 10.0, c + 10.0);
    } else {
      // Cold: anywhere in the world, 1 to 2 chunks per axis.
      const glm::dvec3 c(Uniform(lo.x, hi.x), Uniform(lo.y, hi.y), Uniform(lo.z, hi.z));
      m = Chance(50) ? SphereMessage(id, c, Uniform(1, chunk))
                     : BoxMessage(id, c, c + glm::dvec3(Uniform(0, chunk)));
    }
    // Held entries: real keys with a wrong or a remembered hash.
    for (int k = static_cast<int>(Below(4)); k > 0; --k) {
      pb::HeldChunk* h = m.mutable_region()->add_held();
      const auto known = held_.begin();
      if (known != held_.end() && Chance(70)) {
        h->mutable_key()->CopyFrom(known->second.first);
        h->set_hash(known->second.second);
        held_.erase(known);
      } else {
        h->mutable_key()->set_x(static_cast<int32_t>(Below(64)) - 32);
        h->set_hash(rng_());
      }
    }
    return m;
  }

  void Request(RawConnection& c) {
    uint32_t id = next_id_++;
    if (!open_.empty() && Chance(10)) id = *open_.begin();  // DUPLICATE_REQUEST
    if (Chance(3)) id = 0;                                  // reserved
    std::string bytes = RawConnection::Frame(RandomRegion(id));
    if (id != 0 && !open_.count(id)) open_.insert(id);
    sent_ids_.insert(id);
    if (Chance(30)) {
      bytes += RawConnection::Frame(CancelMessage(id));                  // right behind it
      if (Chance(30)) bytes += RawConnection::Frame(CancelMessage(id));  // twice
    }
    Send(c, bytes);
  }

  void CancelSomething(RawConnection& c) {
    uint32_t id = Chance(20) ? 1000000 + static_cast<uint32_t>(Below(1000)) : 0;  // unknown
    if (id == 0 && !open_.empty()) {
      auto it = open_.begin();
      std::advance(it, static_cast<long>(Below(open_.size())));
      id = *it;
    }
    sent_ids_.insert(id);
    Send(c, CancelMessage(id));
  }

  // Reads what arrives within `window`, checking each message.
  void Read(RawConnection& c, milliseconds window) {
    const auto until = Clock::now() + window;
    while (c.connected()) {
      const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
      if (left.count() <= 0) return;
      pb::ServerMessage m;
      const RawConnection::Status s = c.Receive(&m, left);
      if (s == RawConnection::Status::kTimeout) return;
      if (s == RawConnection::Status::kBadFrame) {
        tally_->Fail("the server sent a malformed frame");
        c.Close();
        return;
      }
      if (s != RawConnection::Status::kOk) {
        ++tally_->closed_by_server;
        c.Close();
        return;
      }
      Check(m);
    }
  }

  void Check(const pb::ServerMessage& m) {
    ++tally_->messages;
    if (m.has_chunk()) {
      ++tally_->chunks;
      if (!sent_ids_.count(m.chunk().request_id())) tally_->Fail("a chunk for an id never sent");
      if (held_.size() < 64) {
        held_[{m.chunk().key().x(), m.chunk().key().y(), m.chunk().key().z()}] = {m.chunk().key(),
                                                                                  m.chunk().hash()};
      }
    } else if (m.has_complete()) {
      if (!sent_ids_.count(m.complete().request_id()))
        tally_->Fail("a Complete for an id never sent");
      open_.erase(m.complete().request_id());
    } else if (m.has_pong()) {
      if (pings_.erase(m.pong().nonce()) != 1) tally_->Fail("a Pong with a nonce never sent");
    } else if (m.has_error()) {
      ++tally_->errors;
      if (m.error().request_id() != 0 && !sent_ids_.count(m.error().request_id())) {
        tally_->Fail("an Error for an id never sent: " + m.ShortDebugString());
      }
    }
  }

  void End(RawConnection& c) {
    if (!c.connected()) return;
    switch (Below(6)) {
      case 0:
        c.Close();
        return;
      case 1:
        c.Reset();
        return;
      case 2: {
        // Half a frame, then gone.
        const std::string frame = RawConnection::Frame(RandomRegion(next_id_++));
        Send(c, frame.substr(0, 1 + Below(frame.size() - 1)));
        if (Chance(50)) {
          c.Close();
        } else {
          c.Reset();
        }
        return;
      }
      case 3:
        // Half-close: the server answers what is open, then closes.
        c.ShutdownWrite();
        ReadToEnd(c, kReceiveTimeout);
        return;
      case 4:
        if (Chance(20)) {
          // Silence: the server must time the connection out (idle or stalled write).
          ReadToEnd(c, milliseconds(4 * kIdleTimeoutMs));
          return;
        }
        [[fallthrough]];
      default:
        Read(c, milliseconds(Below(500)));
        c.Close();
    }
  }

  void ReadToEnd(RawConnection& c, milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (c.connected() && Clock::now() < until) {
      Read(c, std::chrono::duration_cast<milliseconds>(until - Clock::now()));
    }
    c.Close();
  }

  const uint16_t port_;
  const pb::WorldInfo info_;
  std::mt19937_64 rng_;
  Tally* tally_;
  uint32_t next_id_ = 1;
  std::set<uint32_t> open_, sent_ids_;
  std::set<uint64_t> pings_;
  std::map<std::tuple<int, int, int>, std::pair<pb::ChunkKey, uint64_t>> held_;
};

TEST(ChaosTest, TheServerIsLeftCleanAfterRandomClientBehaviour) {
  const uint64_t seed = EnvOr("CAVE_CHAOS_SEED", static_cast<uint64_t>(::time(nullptr)));
  const auto seconds = std::chrono::seconds(EnvOr("CAVE_CHAOS_SECONDS", kDefaultSeconds));
  std::printf("chaos: seed %llu (replay with CAVE_CHAOS_SEED=%llu)\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed));
  RecordProperty("seed", std::to_string(seed));

  ServerProcess server;
  std::string error;
  const std::string config = WriteConfig("handshake_timeout_ms = 3000\nmax_send_queue_bytes = " +
                                         std::to_string(kSendQueueBytes) + "\n");
  ASSERT_TRUE(server.Start(
      {"--threads", "2", "--cache-mb", std::to_string(kCacheMb), "--config", config}, &error))
      << error;
  const pid_t pid = server.pid();
  const int fds_before = CountOpenFds(pid);
  const uint64_t rss_before = RssBytes(pid);
  pb::WorldInfo info;
  {
    RawConnection probe;
    ASSERT_TRUE(Handshake(&probe, server.port(), &info, &error)) << error;
  }

  Tally tally;
  const auto start = Clock::now();
  const auto deadline = start + seconds;
  std::vector<std::thread> threads;
  for (int i = 0; i < kConnections; ++i) {
    threads.emplace_back([&, i] {
      ChaosClient(server.port(), info, seed * 1000003 + static_cast<uint64_t>(i), &tally)
          .Run(deadline);
    });
  }
  for (std::thread& t : threads) t.join();
  const double ran_s = std::chrono::duration<double>(Clock::now() - start).count();
  for (const std::string& f : tally.failures) ADD_FAILURE() << f;

  const Leftovers left = WaitForCleanup(pid, fds_before, milliseconds(20000));
  const auto settled = Clock::now();
  EXPECT_EQ(left.close_wait, 0);
  EXPECT_LE(left.fds, fds_before);  // more is a leak (the baseline may hold a start-up fd)
  std::this_thread::sleep_until(settled + milliseconds(kIdleTimeoutMs));
  const double cpu = CpuOver(pid, milliseconds(2000));
  EXPECT_LT(cpu, 0.1) << "CPU seconds in 2 s after settling";
  const uint64_t rss_after = RssBytes(pid);
  // The caches that fill as the regions are generated count at their budgets: the chunk
  // cache (--cache-mb) and the shared brick cache of raw classification (its default
  // budget; before the first request it holds nothing).
  const uint64_t rss_bound = rss_before + (kCacheMb << 20) + WorldField::kDefaultBrickCacheBytes +
                             kConnections * kPerConnectionBytes;
#if defined(__SANITIZE_ADDRESS__)
  // ASan's quarantine and shadow memory make RSS meaningless as a bound.
  (void)rss_bound;
#else
  EXPECT_LE(rss_after, rss_bound);
#endif
  std::printf(
      "chaos: %d clients, %.1f s, %llu connections, %llu operations, %llu messages (%llu chunks, "
      "%llu errors), %llu closed by the server; fds %d -> %d, CLOSE-WAIT %d, RSS %.1f -> %.1f MB "
      "(bound %.1f), CPU %.3f s in 2 s after settling\n",
      kConnections, ran_s, static_cast<unsigned long long>(tally.connections.load()),
      static_cast<unsigned long long>(tally.operations.load()),
      static_cast<unsigned long long>(tally.messages.load()),
      static_cast<unsigned long long>(tally.chunks.load()),
      static_cast<unsigned long long>(tally.errors.load()),
      static_cast<unsigned long long>(tally.closed_by_server.load()), fds_before, left.fds,
      left.close_wait, rss_before / 1e6, rss_after / 1e6, rss_bound / 1e6, cpu);

  // A well-behaved client still gets a valid region: the reference client's fetch,
  // every hash checked and the region welded and validated.
  const glm::dvec3 spawn = ToVec(info.spawn());
  const std::string stats = TestFile("fetch.json");
  std::vector<std::string> fetch = {CAVE_CLIENT_BIN, "fetch",   "--server", server.address(),
                                    "--quiet",       "--stats", stats,      "--box"};
  for (const glm::dvec3& v : {spawn - 20.0, spawn + 20.0}) {
    for (int a = 0; a < 3; ++a) fetch.push_back(std::to_string(v[a]));
  }
  const ProgramResult f = RunProgram(fetch, milliseconds(60000), TestFile("fetch.err"));
  EXPECT_EQ(f.exit_code, 0) << f.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(stats), nullptr, false);
  ASSERT_TRUE(j.is_object()) << f.err;
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["seamless"].get<bool>());
  EXPECT_EQ(j["hash_failures"], 0);
  EXPECT_GT(j["chunks"].get<int>(), 0);
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0);
}

}  // namespace
}  // namespace cave::test
