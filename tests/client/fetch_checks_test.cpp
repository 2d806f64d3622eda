// `cave-client fetch` against a scripted fake server in the test process: the client's
// checks must catch a server that sends a wrong hash, a chunk under the wrong key, too
// few chunks, or nothing at all (fetch exits non-zero when anything fails). The fake speaks the
// real protocol (proto/frame_codec.h, proto/protocol_convert.h) over a plain POSIX socket on
// 127.0.0.1 and sends empty chunks (no surface), which are cheap and still carry the canonical
// encoding.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/chunk/chunk_encoding.h"
#include "common/chunk/region.h"
#include "tests/client/server_process.h"
#include "tests/client/test_session.h"
#include "tests/common/protocol/small_world_info.h"

namespace cave::test {
namespace {

// What the fake does with the chunks of a request before sending them.
using Script = std::function<void(std::vector<p::ChunkData>*)>;

// Accepts one connection, answers Hello with a WorldInfo of a small world and each
// RegionRequest (if `answer_request`) with the region's chunks as `script`
// leaves them and a RegionComplete, until the client closes.
class FakeServer {
 public:
  explicit FakeServer(Script script, bool answer_request = true)
      : script_(std::move(script)), answer_request_(answer_request) {
    listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
        ::listen(listener_, 1) != 0 ||
        ::getsockname(listener_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
      ADD_FAILURE() << "cannot listen on 127.0.0.1";
      return;
    }
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] { Serve(); });
  }
  ~FakeServer() {
    ::shutdown(listener_, SHUT_RDWR);
    ::close(listener_);
    if (thread_.joinable()) thread_.join();
  }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

  static p::WorldInfo Info() {
    p::WorldInfo w = SmallWorldInfo();
    w.generator_version = 1;
    w.world_name = "fake";
    w.encodings = {};  // an older server's WorldInfo: raw chunks only
    return w;
  }

 private:
  void Serve() {
    const int fd = ::accept4(listener_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) return;
    FrameDecoder decoder(1 << 16);
    auto next = [&]() -> std::optional<p::ClientMessage> {
      std::string payload;
      while (decoder.Next(&payload) != FrameDecoder::Status::kFrame) {
        char buffer[4096];
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n <= 0) return std::nullopt;
        decoder.Feed(buffer, static_cast<size_t>(n));
      }
      Expected<p::ClientMessage> m = ParseClientMessage(payload);
      if (!m) return std::nullopt;
      return *std::move(m);
    };
    auto send = [&](const p::ServerMessage& m) {
      std::string frame;
      AppendFrame(SerializeServerMessage(m), &frame);
      return ::send(fd, frame.data(), frame.size(), MSG_NOSIGNAL) ==
             static_cast<ssize_t>(frame.size());
    };
    const p::WorldInfo info = Info();
    for (;;) {
      const std::optional<p::ClientMessage> m = next();
      if (!m) break;
      if (std::holds_alternative<p::Hello>(*m)) {
        send(info);
      } else if (const auto* r = std::get_if<p::RegionRequest>(&*m); r && answer_request_) {
        const std::vector<ChunkKey> keys =
            ChunksOfBox(r->box_min, r->box_max, info.voxel_size, info.chunk_size);
        std::vector<p::ChunkData> chunks;
        for (const ChunkKey& k : keys) {
          ChunkMesh empty;
          empty.key = k;
          empty.chunk_size = static_cast<int>(info.chunk_size);
          const std::string bytes = EncodeChunk(empty, info.generator_version);
          chunks.push_back({r->request_id, k, HashBytes(bytes), true, bytes});
        }
        script_(&chunks);
        for (const p::ChunkData& c : chunks) send(c);
        send(p::RegionComplete{r->request_id, static_cast<uint32_t>(keys.size()),
                               static_cast<uint32_t>(chunks.size()), 0, false});
      } else if (const auto* ping = std::get_if<p::Ping>(&*m)) {
        send(p::Pong{ping->nonce});
      }
    }
    ::close(fd);
  }

  const Script script_;
  const bool answer_request_;
  int listener_ = -1;
  uint16_t port_ = 0;
  std::thread thread_;
};

// A box of 2 x 2 x 2 chunks of the fake world.
const glm::dvec3 kLo(-8, -8, -8), kHi(8, 8, 8);

TEST(FetchChecksTest, AcceptsAWellBehavedServer) {
  FakeServer fake([](std::vector<p::ChunkData>*) {});
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "good", {"--timeout", "10"});
  EXPECT_EQ(f.exit_code, 0) << f.err;
  ASSERT_TRUE(f.stats.is_object()) << f.err;
  EXPECT_TRUE(f.stats["ok"].get<bool>());
  EXPECT_EQ(f.stats["chunks"], 8);
  EXPECT_EQ(f.stats["chunks_with_surface"], 0);
  EXPECT_EQ(f.stats["world"], "fake");
}

TEST(FetchChecksTest, CatchesAWrongHash) {
  FakeServer fake([](std::vector<p::ChunkData>* chunks) { (*chunks)[3].hash ^= 0x100; });
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "hash", {"--timeout", "10"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  ASSERT_TRUE(f.stats.is_object()) << f.err;
  EXPECT_EQ(f.stats["hash_failures"], 1);
  EXPECT_FALSE(f.stats["ok"].get<bool>());
}

TEST(FetchChecksTest, CatchesCorruptBytesUnderAMatchingHash) {
  // Bytes that do not decode, with the hash recomputed so that only decoding catches it.
  FakeServer fake([](std::vector<p::ChunkData>* chunks) {
    p::ChunkData& c = (*chunks)[0];
    c.mesh = c.mesh.str().substr(0, c.mesh.size() - 1);
    c.hash = HashBytes(c.mesh);
  });
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "corrupt", {"--timeout", "10"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("does not decode"), std::string::npos) << f.err;
}

TEST(FetchChecksTest, CatchesAChunkUnderTheWrongKey) {
  // Chunk 1's (valid, hashed) bytes announced as chunk 0, chunk 0 never sent.
  FakeServer fake([](std::vector<p::ChunkData>* chunks) {
    (*chunks)[1].key = (*chunks)[0].key;
    chunks->erase(chunks->begin());
  });
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "key", {"--timeout", "10"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("decodes to chunk"), std::string::npos) << f.err;
}

TEST(FetchChecksTest, CatchesAMissingChunk) {
  FakeServer fake([](std::vector<p::ChunkData>* chunks) { chunks->pop_back(); });
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "missing", {"--timeout", "10"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("missing"), std::string::npos) << f.err;
}

TEST(FetchChecksTest, CatchesAChunkOutsideTheRegion) {
  FakeServer fake([](std::vector<p::ChunkData>* chunks) {
    p::ChunkData extra = chunks->back();
    extra.key.x += 10;
    chunks->push_back(extra);
  });
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "extra", {"--timeout", "10"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("not in the region"), std::string::npos) << f.err;
}

TEST(FetchChecksTest, TimesOutOnASilentServer) {
  FakeServer fake([](std::vector<p::ChunkData>*) {}, /*answer_request=*/false);
  const auto start = Clock::now();
  const FetchRun f = RunFetch(fake.address(), kLo, kHi, "silent", {"--timeout", "1"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("timed out"), std::string::npos) << f.err;
  EXPECT_LT(Clock::now() - start, milliseconds(10000));
}

}  // namespace
}  // namespace cave::test
