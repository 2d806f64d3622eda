// WebSocketSession over a fake link and a real Asio strand: the same conversation as
// TCP (Hello, a region, RegionComplete), the framing errors (text, fragmented, empty,
// oversized frames), the handshake deadline, backpressure on the reader while the link
// is slow, and a disconnect in the middle of a request.
#include "server/websocket_session.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <asio/executor_work_guard.hpp>
#include <asio/io_context.hpp>
#include <asio/strand.hpp>

#include "proto/protocol_convert.h"

namespace cave {
namespace {

namespace p = protocol;
using namespace std::chrono_literals;

// Every job completes at once with a 100-byte chunk.
class ImmediateSource : public ChunkSource {
 public:
  void Submit(ChunkJob job) override {
    auto chunk = std::make_shared<CachedChunk>();
    chunk->hash = 1;
    chunk->bytes = std::string(100, 'c');
    job.done(chunk);
  }
  void Sweep(uint64_t) override {}
};

// Records what the session sends; SendBinary waits while the gate is shut.
class FakeLink : public WebSocketLink {
 public:
  bool SendBinary(const std::string& payload) override {
    std::unique_lock lock(mutex);
    ++attempts;
    changed.notify_all();
    changed.wait(lock, [&] { return open_gate || broken; });
    if (broken) return false;
    auto m = ParseServerMessage(payload);
    EXPECT_TRUE(m.has_value()) << m.error();
    if (m) sent.push_back(*m);
    changed.notify_all();
    return true;
  }
  void Close() override {
    std::lock_guard lock(mutex);
    closed = true;
    changed.notify_all();
  }
  // Waits until `done()` holds (under the lock); false after 10 s.
  template <typename F>
  bool WaitFor(F done) {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, 10s, done);
  }
  template <typename T>
  size_t Count() {
    std::lock_guard lock(mutex);
    size_t n = 0;
    for (const auto& m : sent) n += std::holds_alternative<T>(m);
    return n;
  }
  // The socket died: sends fail from now on.
  void Break() {
    std::lock_guard lock(mutex);
    broken = true;
    changed.notify_all();
  }
  // SendBinary calls so far (returned or waiting at the gate).
  size_t attempts = 0;
  void SetGate(bool open) {
    std::lock_guard lock(mutex);
    open_gate = open;
    changed.notify_all();
  }

  std::mutex mutex;
  std::condition_variable changed;
  std::vector<p::ServerMessage> sent;
  bool closed = false;
  bool open_gate = true;
  bool broken = false;
};

p::WorldInfo TestWorld() {
  p::WorldInfo w;
  w.voxel_size = 0.5;
  w.chunk_size = 32;
  w.bounds_min = glm::dvec3(-64);
  w.bounds_max = glm::dvec3(64);
  return w;
}

class WebSocketSessionTest : public ::testing::Test {
 protected:
  WebSocketSessionTest() : registry_(4, &stats_) {
    config_.handshake_timeout_ms = 5000;
    config_.max_frame_bytes = 1024;
    config_.max_chunks_in_flight = 4;
    config_.max_send_queue_bytes = 400;  // about three chunks
    context_ = {&config_, &world_, &source_, &stats_, &registry_};
  }
  ~WebSocketSessionTest() override {
    if (session_) session_->OnDisconnected();
    session_.reset();
    work_.reset();
    io_thread_.join();
  }

  void Start() {
    session_ = std::make_shared<WebSocketSession>(asio::make_strand(io_), registry_.NextId(),
                                                  context_, &link_);
    session_->Start(registry_.Admit(session_));
  }
  bool Frame(const p::ClientMessage& m) {
    const std::string bytes = SerializeClientMessage(m);
    return session_->OnFrame(WebSocketSession::kBinary, true, bytes.data(), bytes.size());
  }
  void Hello() {
    Frame(p::Hello{1, "test"});
    ASSERT_TRUE(link_.WaitFor([&] { return !link_.sent.empty(); }));
    ASSERT_TRUE(std::holds_alternative<p::WorldInfo>(link_.sent.front()));
  }
  // The one Error sent, after which the link is closed.
  std::optional<p::Error> FatalError() {
    if (!link_.WaitFor([&] { return link_.closed; })) return std::nullopt;
    std::lock_guard lock(link_.mutex);
    for (const auto& m : link_.sent) {
      if (auto* e = std::get_if<p::Error>(&m)) return *e;
    }
    return std::nullopt;
  }
  static p::RegionRequest Box(uint32_t id, double half) {
    p::RegionRequest r;
    r.request_id = id;
    r.kind = p::RegionRequest::Kind::kBox;
    r.box_min = glm::dvec3(-half);
    r.box_max = glm::dvec3(half);
    return r;
  }

  ServerConfig config_;
  p::WorldInfo world_ = TestWorld();
  ImmediateSource source_;
  ServerStats stats_;
  SessionRegistry registry_;
  SessionContext context_;
  FakeLink link_;
  asio::io_context io_;
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work_{
      io_.get_executor()};
  std::thread io_thread_{[this] { io_.run(); }};
  std::shared_ptr<WebSocketSession> session_;
};

TEST_F(WebSocketSessionTest, HelloThenARegionStreamsItsChunksAndCompletes) {
  Start();
  Hello();
  Frame(Box(5, 20));  // [-20, 20]^3 m: 4 x 4 x 4 chunks of 16 m
  ASSERT_TRUE(link_.WaitFor([&] {
    for (const auto& m : link_.sent) {
      if (auto* c = std::get_if<p::RegionComplete>(&m)) return c->request_id == 5;
    }
    return false;
  }));
  EXPECT_EQ(link_.Count<p::ChunkData>(), 64u);
  EXPECT_FALSE(link_.closed);
}

TEST_F(WebSocketSessionTest, ATextFrameIsBadFrameAndCloses) {
  Start();
  EXPECT_TRUE(session_->OnFrame(WebSocketSession::kText, true, "hi", 2));
  auto e = FatalError();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, p::ErrorCode::kBadFrame);
  EXPECT_TRUE(e->fatal);
}

TEST_F(WebSocketSessionTest, AFragmentedMessageIsBadFrame) {
  Start();
  Hello();
  const std::string bytes = SerializeClientMessage(p::Ping{7});
  session_->OnFrame(WebSocketSession::kBinary, false, bytes.data(), bytes.size());
  auto e = FatalError();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, p::ErrorCode::kBadFrame);
}

TEST_F(WebSocketSessionTest, AnEmptyFrameIsBadFrame) {
  Start();
  session_->OnFrame(WebSocketSession::kBinary, true, "", 0);
  auto e = FatalError();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, p::ErrorCode::kBadFrame);
}

TEST_F(WebSocketSessionTest, AFrameOverTheCapIsFrameTooLarge) {
  Start();
  Hello();
  const std::string big(config_.max_frame_bytes + 1, 'x');
  session_->OnFrame(WebSocketSession::kBinary, true, big.data(), big.size());
  auto e = FatalError();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, p::ErrorCode::kFrameTooLarge);
}

TEST_F(WebSocketSessionTest, GarbageAfterTheHandshakeIsBadMessageAndNotFatal) {
  Start();
  Hello();
  session_->OnFrame(WebSocketSession::kBinary, true, "\xff\xff\xff", 3);
  ASSERT_TRUE(link_.WaitFor([&] { return link_.sent.size() >= 2; }));
  Frame(p::Ping{9});
  ASSERT_TRUE(link_.WaitFor([&] { return link_.sent.size() >= 3; }));
  std::lock_guard lock(link_.mutex);
  auto* e = std::get_if<p::Error>(&link_.sent[1]);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, p::ErrorCode::kBadMessage);
  EXPECT_FALSE(e->fatal);
  auto* pong = std::get_if<p::Pong>(&link_.sent[2]);
  ASSERT_TRUE(pong);
  EXPECT_EQ(pong->nonce, 9u);
  EXPECT_FALSE(link_.closed);
}

TEST_F(WebSocketSessionTest, NoHelloWithinTheHandshakeTimeoutIsTimeout) {
  config_.handshake_timeout_ms = 100;
  Start();
  auto e = FatalError();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, p::ErrorCode::kTimeout);
}

TEST_F(WebSocketSessionTest, ASlowLinkHoldsTheReaderBack) {
  Start();
  Hello();
  link_.SetGate(false);
  // The reader sends a region of 64 chunks of about 120 bytes (far over the 400-byte
  // cap), then a Ping: it may return from the region's frame (the chunks are queued
  // after the handler took it, as on TCP) but not from the Ping while the link is stuck.
  std::atomic<int> frames{0};
  std::thread reader([&] {
    Frame(Box(1, 20));
    ++frames;
    Frame(p::Ping{1});
    ++frames;
  });
  ASSERT_TRUE(link_.WaitFor([&] { return link_.attempts > 0; }));
  std::this_thread::sleep_for(300ms);  // time for the strand to fill the queue
  EXPECT_LT(frames.load(), 2) << "the reader was not held back";
  link_.SetGate(true);
  reader.join();
  EXPECT_EQ(frames.load(), 2);
  ASSERT_TRUE(link_.WaitFor([&] {
    size_t chunks = 0;
    for (const auto& m : link_.sent) chunks += std::holds_alternative<p::ChunkData>(m);
    return chunks == 64;
  })) << link_.Count<p::ChunkData>()
      << " chunks of 64";
  EXPECT_TRUE(link_.WaitFor([&] {
    for (const auto& m : link_.sent) {
      if (std::holds_alternative<p::Pong>(m)) return true;
    }
    return false;
  }));
}

TEST_F(WebSocketSessionTest, ADisconnectDropsTheWorkAndLeavesTheRegistry) {
  Start();
  Hello();
  link_.SetGate(false);
  Frame(Box(1, 20));
  EXPECT_EQ(registry_.live(), 1u);
  link_.Break();
  session_->OnDisconnected();  // joins the writer: the link is not called after this
  session_.reset();
  for (int i = 0; i < 500 && registry_.live() > 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(registry_.live(), 0u);
  EXPECT_EQ(link_.Count<p::ChunkData>(), 0u);
}

}  // namespace
}  // namespace cave
