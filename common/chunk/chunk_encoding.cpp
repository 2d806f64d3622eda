#include "common/chunk/chunk_encoding.h"

#include <cassert>
#include <cstring>

#include <xxhash.h>

namespace cave {
namespace {

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  bool U32(uint32_t* v) {
    if (bytes_.size() - pos_ < 4) return false;
    *v = 0;
    for (int i = 0; i < 4; ++i)
      *v |= static_cast<uint32_t>(static_cast<uint8_t>(bytes_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return true;
  }
  bool U8(uint8_t* v) {
    if (pos_ >= bytes_.size()) return false;
    *v = static_cast<uint8_t>(bytes_[pos_++]);
    return true;
  }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  const std::string& bytes_;
  size_t pos_ = 0;
};

constexpr char kMagic[4] = {'C', 'V', 'C', 'H'};
// Magic, version, key (3), chunk size, vertex count, triangle count.
constexpr size_t kHeaderBytes = 8 * 4;

}  // namespace

std::string EncodeChunk(const ChunkMesh& m, uint32_t generator_version) {
  // Sized once and written through a cursor (little-endian, byte by byte, so the bytes
  // do not depend on the host's order).
  const size_t size = kHeaderBytes + m.positions.size() * 12 + m.normals.size() * 4 +
                      m.copies.size() + m.border.size() + m.triangles.size() * 12;
  std::string out(size, '\0');
  char* p = out.data();
  const auto put = [&p](uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<char>((v >> (8 * i)) & 0xff);
  };
  std::memcpy(p, kMagic, 4);
  p += 4;
  put(generator_version);
  put(static_cast<uint32_t>(m.key.x));
  put(static_cast<uint32_t>(m.key.y));
  put(static_cast<uint32_t>(m.key.z));
  put(static_cast<uint32_t>(m.chunk_size) | static_cast<uint32_t>(m.key.level) << 24);
  put(static_cast<uint32_t>(m.positions.size()));
  put(static_cast<uint32_t>(m.triangles.size()));
  for (const glm::ivec3& q : m.positions) {
    put(static_cast<uint32_t>(q.x));
    put(static_cast<uint32_t>(q.y));
    put(static_cast<uint32_t>(q.z));
  }
  for (uint32_t n : m.normals) put(n);
  for (uint8_t c : m.copies) *p++ = static_cast<char>(c);
  for (uint8_t b : m.border) *p++ = static_cast<char>(b);
  for (const Triangle& t : m.triangles) {
    for (uint32_t i : t) put(i);
  }
  assert(p == out.data() + out.size());
  return out;
}

Expected<ChunkMesh> DecodeChunk(const std::string& bytes, uint32_t* generator_version,
                                uint64_t max_triangles) {
  auto fail = [](const char* why) { return Unexpected(why); };
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, 4) != 0)
    return fail("bad chunk magic");
  Reader r(bytes);
  uint32_t magic = 0, version = 0, kx = 0, ky = 0, kz = 0, size = 0, vertices = 0, triangles = 0;
  r.U32(&magic);
  r.U32(&version);
  r.U32(&kx);
  r.U32(&ky);
  r.U32(&kz);
  r.U32(&size);
  r.U32(&vertices);
  r.U32(&triangles);
  if (triangles > max_triangles || vertices > 3 * uint64_t{triangles})
    return fail("chunk counts out of range");
  const uint64_t need = uint64_t{vertices} * 18 + uint64_t{triangles} * 12;
  if (r.remaining() != need) return fail("chunk size does not match its counts");
  ChunkMesh m;
  const uint32_t level = size >> 24;
  size &= 0xffffff;
  if (level > kMaxLevel) return fail("chunk level out of range");
  if (size == 0 || size > 4096) return fail("chunk size out of range");
  m.key = {static_cast<int32_t>(kx), static_cast<int32_t>(ky), static_cast<int32_t>(kz),
           static_cast<int32_t>(level)};
  m.chunk_size = static_cast<int>(size);
  m.positions.resize(vertices);
  m.normals.resize(vertices);
  m.copies.resize(vertices);
  m.border.resize(vertices);
  m.triangles.resize(triangles);
  for (glm::ivec3& p : m.positions) {
    uint32_t x = 0, y = 0, z = 0;
    r.U32(&x);
    r.U32(&y);
    r.U32(&z);
    p = glm::ivec3(static_cast<int32_t>(x), static_cast<int32_t>(y), static_cast<int32_t>(z));
  }
  for (uint32_t& n : m.normals) r.U32(&n);
  for (uint8_t& c : m.copies) r.U8(&c);
  for (uint8_t& b : m.border) r.U8(&b);
  for (Triangle& t : m.triangles) {
    for (uint32_t& i : t) {
      r.U32(&i);
      if (i >= vertices) return fail("chunk index out of range");
    }
  }
  *generator_version = version;
  return m;
}

uint64_t HashBytes(const std::string& bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

}  // namespace cave
