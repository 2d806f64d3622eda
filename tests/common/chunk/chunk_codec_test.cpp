// The wire encodings: exact round trips to the canonical bytes, canonical order, and
// clean errors for damaged payloads (run under the asan preset for the over-read part).
#include "common/chunk/chunk_codec.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <zstd.h>

#include "common/chunk/chunk_encoding.h"
#include "common/chunk/chunk_generator.h"
#include "tests/common/chunk/test_worlds.h"

namespace cave {
namespace {

using testing::MustBuild;
using testing::TwoChamberSpec;

// Canonical encodings of the two-chamber world's chunks that hold surface.
const std::vector<std::string>& Chunks() {
  static const std::vector<std::string> chunks = [] {
    const World world = MustBuild(TwoChamberSpec());
    const WorldField field(world);
    std::vector<std::string> out;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 0; ++y)
        for (int x = 0; x <= 2; ++x) {
          ChunkMesh m = GenerateChunk(field, {x, y, z}).mesh;
          if (m.empty()) continue;
          CanonicalizeOrder(&m);
          out.push_back(EncodeChunk(m, kGeneratorVersion));
        }
    return out;
  }();
  return chunks;
}

// A canonical mesh by hand: a strip of `n` triangles whose positions span `span`.
std::string Strip(int n, int32_t span) {
  ChunkMesh m;
  m.key = {3, -4, 5};
  m.chunk_size = 32;
  for (int i = 0; i < n + 2; ++i) {
    m.positions.push_back(
        {static_cast<int32_t>(int64_t{i} * span / (n + 1) - span / 2), (i % 2) * 1000 - 7, -i});
    m.normals.push_back(0x7fff0000u + static_cast<uint32_t>(i));
    m.copies.push_back(static_cast<uint8_t>(i % 3));
    m.border.push_back(static_cast<uint8_t>(i % 64));
  }
  for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i) {
    m.triangles.push_back(i % 2 ? Triangle{i + 1, i, i + 2} : Triangle{i, i + 1, i + 2});
  }
  CanonicalizeOrder(&m);
  return EncodeChunk(m, kGeneratorVersion);
}

std::string MustDecode(const std::string& payload) {
  Expected<std::string> out = DecodeMesh(payload, MeshEncoding::kMeshopt);
  EXPECT_TRUE(out) << out.error();
  return out ? *std::move(out) : std::string();
}

TEST(ChunkCodec, NamesRoundTrip) {
  EXPECT_EQ(MeshEncodingFromName("raw"), MeshEncoding::kRaw);
  EXPECT_EQ(MeshEncodingFromName("meshopt"), MeshEncoding::kMeshopt);
  EXPECT_FALSE(MeshEncodingFromName("draco"));
  EXPECT_STREQ(MeshEncodingName(static_cast<MeshEncoding>(9)), "unknown");
}

TEST(ChunkCodec, MeshoptDecodesToTheCanonicalBytesExactly) {
  ASSERT_GE(Chunks().size(), 4u);
  size_t raw = 0, packed = 0;
  for (const std::string& canonical : Chunks()) {
    const std::string payload = EncodeMesh(canonical, MeshEncoding::kMeshopt);
    EXPECT_EQ(MustDecode(payload), canonical);
    raw += canonical.size();
    packed += payload.size();
  }
  EXPECT_LT(packed * 3, raw) << "meshopt should be far smaller than raw";
}

TEST(ChunkCodec, RawIsTheCanonicalBytes) {
  const std::string& canonical = Chunks().front();
  EXPECT_EQ(EncodeMesh(canonical, MeshEncoding::kRaw), canonical);
  const Expected<std::string> raw = DecodeMesh(canonical, MeshEncoding::kRaw);
  ASSERT_TRUE(raw);
  EXPECT_EQ(*raw, canonical);
}

TEST(ChunkCodec, EmptyAndWideChunksRoundTrip) {
  ChunkMesh empty;
  empty.key = {1, 2, 3};
  empty.chunk_size = 16;
  const std::string e = EncodeChunk(empty, kGeneratorVersion);
  EXPECT_EQ(MustDecode(EncodeMesh(e, MeshEncoding::kMeshopt)), e);
  // Positions spanning more than 16 bits take the 20-byte records.
  for (int32_t span : {1000, 65535, 70000, 2000000000}) {
    const std::string s = Strip(50, span);
    EXPECT_EQ(MustDecode(EncodeMesh(s, MeshEncoding::kMeshopt)), s) << span;
  }
}

TEST(ChunkCodec, CanonicalOrderIsIdempotentAndSmallestFirst) {
  const World world = MustBuild(TwoChamberSpec());
  const WorldField field(world);
  ChunkMesh m = GenerateChunk(field, {0, 0, 0}).mesh;
  ASSERT_FALSE(m.empty());
  const size_t vertices = m.positions.size(), triangles = m.triangles.size();
  CanonicalizeOrder(&m);
  EXPECT_EQ(m.positions.size(), vertices);
  EXPECT_EQ(m.triangles.size(), triangles);
  uint32_t next = 0;  // first-use numbering: a triangle introduces at most next, next+1...
  for (const Triangle& t : m.triangles) {
    EXPECT_TRUE(t[0] < t[1] && t[0] < t[2]);
    for (uint32_t v : t) {
      EXPECT_LE(v, next);
      if (v == next) ++next;
    }
  }
  const std::string once = EncodeChunk(m, kGeneratorVersion);
  CanonicalizeOrder(&m);
  EXPECT_EQ(EncodeChunk(m, kGeneratorVersion), once);
}

TEST(ChunkCodec, EveryTruncationIsACleanError) {
  const std::string payload = EncodeMesh(Chunks().front(), MeshEncoding::kMeshopt);
  for (size_t n = 0; n < payload.size(); ++n) {
    // A copy of exactly n bytes, so that ASan sees any read past its end.
    const std::string cut(payload.data(), n);
    const Expected<std::string> out = DecodeMesh(cut, MeshEncoding::kMeshopt);
    ASSERT_FALSE(out) << n;
    EXPECT_FALSE(out.error().empty());
  }
  EXPECT_FALSE(DecodeMesh(payload + "x", MeshEncoding::kMeshopt));
}

TEST(ChunkCodec, BitFlipsAreCaughtByTheDecoderOrTheHash) {
  std::mt19937_64 rng(12);
  size_t decode_errors = 0, changed = 0;
  for (const std::string& canonical : Chunks()) {
    const std::string payload = EncodeMesh(canonical, MeshEncoding::kMeshopt);
    for (int trial = 0; trial < 200; ++trial) {
      std::string bad = payload;
      const int flips = 1 + static_cast<int>(rng() % 3);
      for (int f = 0; f < flips; ++f)
        bad[rng() % bad.size()] ^= static_cast<char>(1 << (rng() % 8));
      if (bad == payload) continue;
      const Expected<std::string> out = DecodeMesh(bad, MeshEncoding::kMeshopt);
      if (!out) {
        ++decode_errors;
        EXPECT_FALSE(out.error().empty());
      } else if (*out != canonical) {
        // Header fields outside the zstd frame survive decoding; the canonical bytes
        // then differ, so the content hash refuses the chunk.
        EXPECT_NE(HashBytes(*out), HashBytes(canonical));
        ++changed;
      }  // else a bit without meaning (zstd's unused frame header bit): the same chunk
    }
  }
  EXPECT_GT(decode_errors, changed);
}

TEST(ChunkCodec, HostileHeadersAreRefused) {
  std::string payload = EncodeMesh(Chunks().front(), MeshEncoding::kMeshopt);
  auto with_u32 = [&](size_t at, uint32_t v) {
    std::string bad = payload;
    for (int i = 0; i < 4; ++i) bad[at + i] = static_cast<char>(v >> (8 * i));
    return bad;
  };
  EXPECT_FALSE(DecodeMesh(with_u32(28, 1u << 30), MeshEncoding::kMeshopt));     // T huge
  EXPECT_FALSE(DecodeMesh(with_u32(24, 0xffffffffu), MeshEncoding::kMeshopt));  // V huge
  EXPECT_FALSE(DecodeMesh(with_u32(44, 12), MeshEncoding::kMeshopt));           // stride
  EXPECT_FALSE(DecodeMesh(with_u32(48, 0xfffffff0u), MeshEncoding::kMeshopt));  // A
  EXPECT_FALSE(DecodeMesh(with_u32(32, 0x7fffffffu), MeshEncoding::kMeshopt));  // base
  EXPECT_FALSE(DecodeMesh(payload, static_cast<MeshEncoding>(7)));
}

// A small payload whose zstd frame would expand to megabytes (zeros compress
// enormously) is refused before the decoder allocates for it.
TEST(ChunkCodec, ADecompressionBombIsRefusedUpFront) {
  std::string payload = EncodeMesh(Chunks().front(), MeshEncoding::kMeshopt).substr(0, 56);
  const uint32_t v = 50000, t = 100000, a = 1000, b = 1000;
  auto put = [&](size_t at, uint32_t x) {
    for (int i = 0; i < 4; ++i) payload[at + i] = static_cast<char>(x >> (8 * i));
  };
  put(24, v);
  put(28, t);
  put(48, a);
  put(52, b);
  const std::string zeros(a + 4 * size_t{v} + b, '\0');
  std::string frame(ZSTD_compressBound(zeros.size()), '\0');
  frame.resize(ZSTD_compress(frame.data(), frame.size(), zeros.data(), zeros.size(), 3));
  ASSERT_LT(frame.size(), zeros.size() / 256);
  const Expected<std::string> out = DecodeMesh(payload + frame, MeshEncoding::kMeshopt);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().find("implausible"), std::string::npos) << out.error();
}

}  // namespace
}  // namespace cave
