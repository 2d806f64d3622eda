// Flow control against the real cave-server: cancel mid-stream; a client vanishing
// mid-stream; a slow reader held at its cap while another client streams at full speed;
// driven by raw-protocol clients.
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/region.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"
#include "tests/common/base/failure_reason.h"

namespace cave::test {
namespace {

// Few chunks in flight per connection, so that "stopped generating" is a tight bound:
// after a cancel at most this many more chunks can have been started.
constexpr uint32_t kChunksInFlight = 8;

std::string WriteConfig(const std::string& text) {
  const std::string path = TestFile("server.conf");
  std::ofstream(path) << text;
  return path;
}

size_t CountOfBox(const p::WorldInfo& info, const glm::dvec3& lo, const glm::dvec3& hi) {
  return ChunksOfBox(lo, hi, info.voxel_size, static_cast<int>(info.chunk_size)).size();
}

// Reads `n` chunks of request `id`.
void ReadChunks(StreamClient* client, uint32_t id, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const StreamClient::Received r = client->Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    const auto* c = std::get_if<p::ChunkData>(&r.message);
    ASSERT_TRUE(c) << Describe(r);
    EXPECT_EQ(c->request_id, id);
  }
}

// Reads chunks of request `id` until its RegionComplete; *chunks counts them.
p::RegionComplete ReadToComplete(StreamClient* client, uint32_t id, size_t* chunks) {
  for (;;) {
    const StreamClient::Received r = client->Receive(kMessageTimeout);
    if (r.status != StreamClient::Status::kOk) {
      ADD_FAILURE() << Describe(r);
      return {};
    }
    if (std::holds_alternative<p::ChunkData>(r.message)) {
      ++*chunks;
    } else if (const auto* done = std::get_if<p::RegionComplete>(&r.message)) {
      EXPECT_EQ(done->request_id, id);
      return *done;
    } else {
      ADD_FAILURE() << "unexpected " << Describe(r);
      return {};
    }
  }
}

TEST(StreamControlTest, CancelMidStreamStopsTheRequest) {
  ServerProcess server;
  std::string error;
  const std::string config =
      WriteConfig("max_chunks_in_flight = " + std::to_string(kChunksInFlight) + "\n");
  ASSERT_TRUE(server.Start({"--threads", "2", "--config", config}, &error)) << error;
  StreamClient client;
  const std::optional<p::WorldInfo> info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  ASSERT_EQ(info->limits.max_chunks_in_flight, kChunksInFlight);
  const glm::dvec3 lo = info->spawn - glm::dvec3(40, 16, 40),
                   hi = info->spawn + glm::dvec3(40, 16, 40);
  const size_t total = CountOfBox(*info, lo, hi);
  ASSERT_GE(total, 100u);

  ASSERT_EQ(testing::FailureReason(client.Send(BoxRequest(1, lo, hi), kMessageTimeout)), "");
  ReadChunks(&client, 1, 3);
  ASSERT_EQ(testing::FailureReason(client.Send(p::Cancel{1}, kMessageTimeout)), "");
  size_t after = 0;
  const p::RegionComplete done = ReadToComplete(&client, 1, &after);
  EXPECT_TRUE(done.cancelled);
  EXPECT_EQ(done.chunks_total, total);
  EXPECT_EQ(done.chunks_sent, 3 + after);
  EXPECT_LT(done.chunks_sent, total);
  // The connection goes on: the same id may be used again once complete.
  ASSERT_EQ(testing::FailureReason(client.Send(p::Ping{42}, kMessageTimeout)), "");
  const StreamClient::Received pong = client.Receive(kMessageTimeout);
  ASSERT_EQ(pong.status, StreamClient::Status::kOk) << Describe(pong);
  ASSERT_TRUE(std::holds_alternative<p::Pong>(pong.message)) << Describe(pong);
  EXPECT_EQ(std::get<p::Pong>(pong.message).nonce, 42u);
  client.Close();

  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0) << server.Log();
  ASSERT_TRUE(stopped.stats.is_object()) << server.Log();
  const uint64_t generated = stopped.stats["chunks_generated"].get<uint64_t>();
  EXPECT_LE(generated, done.chunks_sent + kChunksInFlight) << stopped.stats.dump();
  EXPECT_LT(generated, total / 4) << stopped.stats.dump();
}

TEST(StreamControlTest, ClientVanishingMidStreamStopsItsWork) {
  ServerProcess server;
  std::string error;
  const std::string config =
      WriteConfig("max_chunks_in_flight = " + std::to_string(kChunksInFlight) + "\n");
  ASSERT_TRUE(server.Start({"--threads", "2", "--config", config}, &error)) << error;
  StreamClient client;
  const std::optional<p::WorldInfo> info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  const glm::dvec3 lo = info->spawn - glm::dvec3(40, 16, 40),
                   hi = info->spawn + glm::dvec3(40, 16, 40);
  const size_t total = CountOfBox(*info, lo, hi);
  ASSERT_EQ(testing::FailureReason(client.Send(BoxRequest(1, lo, hi), kMessageTimeout)), "");
  ReadChunks(&client, 1, 3);
  client.Close();

  // Another client is served normally (one chunk at spawn, inside the vanished region).
  ExpectFetchSucceeds(server.address(), info->spawn, info->spawn, "after");
  // Time in which a server still working for the vanished client would generate the
  // rest of its region (two workers, milliseconds a chunk).
  std::this_thread::sleep_for(milliseconds(1000));
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0) << server.Log();
  ASSERT_TRUE(stopped.stats.is_object()) << server.Log();
  const uint64_t generated = stopped.stats["chunks_generated"].get<uint64_t>();
  const uint64_t sent = stopped.stats["chunks_sent"].get<uint64_t>();
  // Every chunk generated was handed to a connection's send queue, or was in flight when
  // the server learnt the client had gone (at most max_chunks_in_flight). How many were
  // sent before that depends on how soon this process closed after its third chunk (a
  // loaded machine can hold it back while the server streams on), so the bound is on
  // the work done beyond what was sent, not on a count from the start.
  EXPECT_LE(generated, sent + kChunksInFlight) << stopped.stats.dump();
  EXPECT_LT(generated, total) << stopped.stats.dump();
}

TEST(StreamControlTest, ShutdownSaysGoodbyeAndEndsOpenRequests) {
  ServerProcess server;
  std::string error;
  const std::string config =
      WriteConfig("max_chunks_in_flight = " + std::to_string(kChunksInFlight) + "\n");
  ASSERT_TRUE(server.Start({"--threads", "2", "--config", config}, &error)) << error;
  StreamClient client;
  const std::optional<p::WorldInfo> info = ConnectAndHello(&client, server.port(), &error);
  ASSERT_TRUE(info) << error;
  const glm::dvec3 lo = info->spawn - glm::dvec3(40, 16, 40),
                   hi = info->spawn + glm::dvec3(40, 16, 40);
  const size_t total = CountOfBox(*info, lo, hi);
  ASSERT_EQ(testing::FailureReason(client.Send(BoxRequest(1, lo, hi), kMessageTimeout)), "");
  ReadChunks(&client, 1, 2);

  const auto start = Clock::now();
  server.Terminate();
  // Goodbye, the chunks that were in flight, RegionComplete{cancelled}, then the close.
  bool goodbye = false;
  size_t chunks = 2;
  std::optional<p::RegionComplete> done;
  for (;;) {
    const StreamClient::Received r = client.Receive(kMessageTimeout);
    if (r.status != StreamClient::Status::kOk) {
      EXPECT_EQ(r.status, StreamClient::Status::kClosed) << Describe(r);
      break;
    }
    if (std::holds_alternative<p::Goodbye>(r.message)) {
      EXPECT_FALSE(goodbye) << "a second Goodbye";
      goodbye = true;
    } else if (std::holds_alternative<p::ChunkData>(r.message)) {
      EXPECT_FALSE(done) << "a chunk after RegionComplete";
      ++chunks;
    } else if (const auto* c = std::get_if<p::RegionComplete>(&r.message)) {
      EXPECT_TRUE(goodbye) << "RegionComplete before Goodbye";
      done = *c;
    } else {
      ADD_FAILURE() << "unexpected " << Describe(r);
    }
  }
  EXPECT_TRUE(goodbye);
  ASSERT_TRUE(done);
  EXPECT_TRUE(done->cancelled);
  EXPECT_EQ(done->chunks_sent, chunks);
  EXPECT_LT(chunks, total);
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0) << server.Log();
  EXPECT_TRUE(stopped.stats.is_object()) << server.Log();
  // Drained within its bound (drain_timeout_ms, 3 s by default) plus a margin.
  EXPECT_LT(Clock::now() - start, milliseconds(10000));
}

TEST(StreamControlTest, SlowReaderIsHeldAtItsCapWhileAnotherStreams) {
  ServerProcess server;
  std::string error;
  constexpr uint64_t kQueueBytes = 256 * 1024;
  constexpr uint64_t kCacheMb = 16;
  constexpr uint32_t kRequests = 16;
  const std::string config =
      WriteConfig("max_chunks_in_flight = " + std::to_string(kChunksInFlight) +
                  "\nmax_send_queue_bytes = " + std::to_string(kQueueBytes) +
                  "\nmax_requests_in_flight = " + std::to_string(kRequests) + "\n");
  ASSERT_TRUE(server.Start(
      {"--threads", "2", "--cache-mb", std::to_string(kCacheMb), "--config", config}, &error))
      << error;
  const uint64_t rss_at_start_kb = ProcStatusKb(server.pid(), "VmRSS");
  ASSERT_GT(rss_at_start_kb, 0u);

  // The slow reader: a tiny receive buffer, and it never reads. It asks for one region
  // (about 1 MB of mesh) kRequests times over: the repeats come from the cache, so it
  // offers the server far more bytes (~17 MB) than the kernel's socket buffers take (a
  // few MB on loopback) at the cost of generating at most one region.
  StreamClient::Options options;
  options.receive_buffer_bytes = 4096;
  StreamClient slow(options);
  const std::optional<p::WorldInfo> info = ConnectAndHello(&slow, server.port(), &error);
  ASSERT_TRUE(info) << error;
  const glm::dvec3 slow_lo = info->spawn - glm::dvec3(40, 16, 40);
  const glm::dvec3 slow_hi = info->spawn + glm::dvec3(40, 16, 40);
  const size_t slow_chunks = CountOfBox(*info, slow_lo, slow_hi);
  for (uint32_t id = 1; id <= kRequests; ++id) {
    ASSERT_EQ(testing::FailureReason(slow.Send(BoxRequest(id, slow_lo, slow_hi), kMessageTimeout)),
              "");
  }
  // Let it generate its region and fill its caps.
  std::this_thread::sleep_for(milliseconds(1500));

  // Meanwhile another client streams a region beside it (disjoint, freshly generated).
  const glm::dvec3 lo = info->spawn + glm::dvec3(-120, -12, -24);
  const glm::dvec3 hi = info->spawn + glm::dvec3(-56, 12, 24);
  const size_t fast_chunks = CountOfBox(*info, lo, hi);
  const auto start = Clock::now();
  ExpectFetchSucceeds(server.address(), lo, hi, "fast");
  const double fast_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  // Well under a second in Release, seconds under ASan. A server whose pool or I/O
  // threads were blocked by the slow reader's backlog would take far longer or time out.
  EXPECT_LT(fast_seconds, 30.0);

  // Memory stayed bounded: the cache budget plus queues and the workers' scratch. Under
  // AddressSanitizer the allocator keeps a quarantine of freed memory (256 MB by
  // default), so the bound is looser there.
#if defined(__SANITIZE_ADDRESS__)
  constexpr uint64_t kSlackKb = 768 * 1024;
#else
  constexpr uint64_t kSlackKb = 64 * 1024;
#endif
  const uint64_t peak_kb = ProcStatusKb(server.pid(), "VmHWM");
  EXPECT_LT(peak_kb, rss_at_start_kb + kCacheMb * 1024 + kSlackKb)
      << "VmRSS at start " << rss_at_start_kb << " kB";

  // The slow reader was held, not dropped: it cancels everything and hears the end of
  // every request (requests that had already completed answer UNKNOWN_REQUEST).
  for (uint32_t id = 1; id <= kRequests; ++id) {
    ASSERT_EQ(testing::FailureReason(slow.Send(p::Cancel{id}, kMessageTimeout)), "");
  }
  size_t received = 0, completed = 0, cancelled = 0, unknown = 0;
  while (completed < kRequests) {
    const StreamClient::Received r = slow.Receive(kMessageTimeout);
    ASSERT_EQ(r.status, StreamClient::Status::kOk) << Describe(r);
    if (std::holds_alternative<p::ChunkData>(r.message)) {
      ++received;
    } else if (const auto* done = std::get_if<p::RegionComplete>(&r.message)) {
      ++completed;
      cancelled += done->cancelled;
    } else if (const auto* e = std::get_if<p::Error>(&r.message);
               e && e->code == p::ErrorCode::kUnknownRequest) {
      ++unknown;
    } else {
      FAIL() << "unexpected " << Describe(r);
    }
  }
  EXPECT_EQ(unknown, kRequests - cancelled);
  EXPECT_GT(cancelled, 0u);
  // What it got is what the kernel's buffers and the capped queue held when it stopped
  // reading, plus the little sent before the server read the cancels: far from all of
  // it. A server queueing without bound would have written everything by then.
  EXPECT_LT(received, kRequests * slow_chunks / 2);
  slow.Close();

  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0) << server.Log();
  ASSERT_TRUE(stopped.stats.is_object()) << server.Log();
  // Each chunk generated at most once (the repeats come from the cache), and of the slow
  // reader's region only what it took to fill its caps.
  const uint64_t generated = stopped.stats["chunks_generated"].get<uint64_t>();
  EXPECT_GE(generated, fast_chunks) << stopped.stats.dump();
  EXPECT_LT(generated, fast_chunks + slow_chunks / 2) << stopped.stats.dump();
  RecordProperty("fast_seconds", std::to_string(fast_seconds));
  RecordProperty("slow_received", std::to_string(received));
  RecordProperty("peak_rss_kb", std::to_string(peak_kb));
}

}  // namespace
}  // namespace cave::test
