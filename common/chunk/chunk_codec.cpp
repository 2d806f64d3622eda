#include "common/chunk/chunk_codec.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <vector>

#include <meshoptimizer.h>
#include <zstd.h>

namespace cave {
namespace {

// The canonical layout's offsets (chunk_encoding.h) and the records are written with
// memcpy of native integers: the byte order of both formats is little endian.
static_assert(std::endian::native == std::endian::little, "the chunk formats are little endian");

constexpr char kCanonicalMagic[4] = {'C', 'V', 'C', 'H'};
constexpr char kMeshoptMagic[4] = {'C', 'V', 'M', 'Z'};
constexpr size_t kCanonicalHeader = 32;
constexpr size_t kMeshoptHeader = 56;
constexpr uint32_t kNarrowStride = 8, kWideStride = 16;
// The most the decoder lets a zstd frame expand (content / frame bytes), far above what
// the codec's streams compress to.
constexpr size_t kMaxExpansion = 256;

// Record fields (chunk_codec.h): three position offsets of `lane` bytes, then the copy
// id and the border mask.
size_t Lane(uint32_t stride) {
  return stride == kNarrowStride ? 2 : 4;
}

// The octahedral encoding (chunk_mesh.h) of (x, y, z) as the prediction defines it:
// ox = x * (1 / l1), oy = y * (1 / l1) with l1 = |x| + |y| + |z|; if z < 0, ox, oy =
// (1 - |oy|) * sign(ox), (1 - |ox|) * sign(oy) (sign(0) = 1); each then quantised as
// trunc(c * 32767 + (c >= 0 ? 0.5 : -0.5)). 0 for a zero or non-finite vector. Close to
// EncodeOctahedral, not equal to it: it only has to be the same in encoder and decoder.
uint32_t Octahedral(double x, double y, double z) {
  const double l1 = std::abs(x) + std::abs(y) + std::abs(z);
  if (!(l1 > 0.0) || !(l1 < std::numeric_limits<double>::infinity())) return 0;
  const double inv = 1.0 / l1;
  double ox = x * inv, oy = y * inv;
  if (z < 0.0) {
    const double fx = (1.0 - std::abs(oy)) * (ox >= 0.0 ? 1.0 : -1.0);
    const double fy = (1.0 - std::abs(ox)) * (oy >= 0.0 ? 1.0 : -1.0);
    ox = fx;
    oy = fy;
  }
  // |c| <= 1 (x * (1 / l1) may round to just above 1 in magnitude, never past 1 + 2^-52),
  // so the truncation fits an int32 and the result an int16.
  auto snorm = [](double c) {
    return static_cast<uint16_t>(static_cast<int32_t>(c * 32767.0 + (c >= 0.0 ? 0.5 : -0.5)));
  };
  return snorm(ox) | (uint32_t{snorm(oy)} << 16);
}

// The normal predicted for each vertex from the chunk's own triangles, as the layout
// in chunk_codec.h specifies it operation by operation: the encoder and every decoder
// must get the same bits, so nothing here may be reordered (and the build has no FMA
// contraction).
void PredictNormals(const std::vector<double>& p, const uint32_t* indices, size_t triangles,
                    std::vector<double>* sum_buffer, std::vector<uint32_t>* out) {
  const size_t v = p.size() / 3;
  std::vector<double>& sum = *sum_buffer;
  sum.assign(3 * v, 0.0);
  for (size_t k = 0; k < triangles; ++k) {
    const uint32_t* t = indices + 3 * k;
    const double* a = &p[3 * size_t{t[0]}];
    const double* b = &p[3 * size_t{t[1]}];
    const double* c = &p[3 * size_t{t[2]}];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double wx = c[0] - a[0], wy = c[1] - a[1], wz = c[2] - a[2];
    const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    const double d = nx * nx + ny * ny + nz * nz;
    if (!(d > 0.0) || !std::isfinite(d)) continue;
    const double inv = 1.0 / d;  // weight 1 / |n|: inverse area, as the generator's normals
    const double ex = nx * inv, ey = ny * inv, ez = nz * inv;
    for (int corner = 0; corner < 3; ++corner) {
      double* s = &sum[3 * size_t{t[corner]}];
      s[0] += ex;
      s[1] += ey;
      s[2] += ez;
    }
  }
  out->resize(v);
  for (size_t i = 0; i < v; ++i) (*out)[i] = Octahedral(sum[3 * i], sum[3 * i + 1], sum[3 * i + 2]);
}

// Normal residuals: per 16-bit half, the difference actual - predicted (mod 2^16) as a
// zigzag value, so that small differences of either sign are small numbers.
uint32_t Residual(uint32_t actual, uint32_t predicted) {
  uint32_t out = 0;
  for (int h = 0; h < 2; ++h) {
    const auto d =
        static_cast<int16_t>(static_cast<uint16_t>((actual >> (16 * h)) - (predicted >> (16 * h))));
    const auto z = static_cast<uint16_t>((static_cast<uint16_t>(d) << 1) ^ (d < 0 ? 0xffff : 0));
    out |= uint32_t{z} << (16 * h);
  }
  return out;
}
uint32_t Unresidual(uint32_t residual, uint32_t predicted) {
  uint32_t out = 0;
  for (int h = 0; h < 2; ++h) {
    const auto z = static_cast<uint16_t>(residual >> (16 * h));
    const auto d = static_cast<uint16_t>((z >> 1) ^ ((z & 1) ? 0xffff : 0));
    out |= uint32_t{static_cast<uint16_t>((predicted >> (16 * h)) + d)} << (16 * h);
  }
  return out;
}

uint32_t LoadU32(const void* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
uint16_t LoadU16(const void* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}
void StoreU32(char* p, uint32_t v) {
  std::memcpy(p, &v, 4);
}

// Where the arrays of a canonical encoding of V vertices and T triangles start.
struct CanonicalLayout {
  size_t positions, normals, copies, border, indices, end;
  CanonicalLayout(uint64_t v, uint64_t t)
      : positions(kCanonicalHeader),
        normals(positions + 12 * v),
        copies(normals + 4 * v),
        border(copies + v),
        indices(border + v),
        end(indices + 12 * t) {}
};

void PositionsOf(const char* canonical, size_t v, std::vector<double>* out) {
  out->resize(3 * v);
  for (size_t i = 0; i < 3 * v; ++i) {
    int32_t q;
    std::memcpy(&q, canonical + kCanonicalHeader + 4 * i, 4);
    (*out)[i] = static_cast<double>(q);
  }
}

// Rotates the triangle at `t` so that its smallest index comes first (winding kept).
void RotateSmallestFirst(uint32_t* t) {
  if (t[1] < t[0] && t[1] < t[2]) {
    const uint32_t a = t[0];
    t[0] = t[1];
    t[1] = t[2];
    t[2] = a;
  } else if (t[2] < t[0] && t[2] < t[1]) {
    const uint32_t a = t[2];
    t[2] = t[1];
    t[1] = t[0];
    t[0] = a;
  }
}

void SetIndexCodecVersion() {
  // Version 1 (meshoptimizer 0.14+) compresses better than 0; the setting is global to
  // the library, so it is made once.
  static std::once_flag once;
  std::call_once(once, [] { meshopt_encodeIndexVersion(1); });
}

struct ZstdContexts {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_DCtx* d = ZSTD_createDCtx();
  ~ZstdContexts() {
    ZSTD_freeCCtx(c);
    ZSTD_freeDCtx(d);
  }
};
ZstdContexts& Zstd() {
  thread_local ZstdContexts contexts;
  return contexts;
}

// The working arrays of one encode or decode, kept per thread: a client decodes
// thousands of chunks, and fresh zero-filled arrays per chunk (and the page faults of
// their first touch) were over a third of its time (perf, cave-client load). Encode and
// decode never run inside each other, so one set serves both. Contents are meaningless
// between calls.
struct CodecBuffers {
  std::vector<int32_t> q;
  std::vector<unsigned char> records, streams;
  std::vector<uint32_t> indices, predicted;
  std::vector<double> positions, sum;
};
CodecBuffers& Buffers() {
  thread_local CodecBuffers buffers;
  return buffers;
}

std::string EncodeMeshopt(std::string_view canonical) {
  assert(canonical.size() >= kCanonicalHeader &&
         std::memcmp(canonical.data(), kCanonicalMagic, 4) == 0);
  const char* in = canonical.data();
  const uint32_t v = LoadU32(in + 24), t = LoadU32(in + 28);
  const CanonicalLayout at(v, t);
  assert(at.end == canonical.size());
  CodecBuffers& b = Buffers();
  std::vector<int32_t>& q = b.q;
  q.resize(3 * size_t{v});
  if (v > 0) std::memcpy(q.data(), in + at.positions, 12 * size_t{v});
  int32_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < v; ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = i == 0 ? q[3 * i + a] : std::min(lo[a], q[3 * i + a]);
      hi[a] = i == 0 ? q[3 * i + a] : std::max(hi[a], q[3 * i + a]);
    }
  }
  int64_t range = 0;
  for (int a = 0; a < 3; ++a) range = std::max(range, int64_t{hi[a]} - lo[a]);
  const uint32_t stride = range <= 0xffff ? kNarrowStride : kWideStride;
  const size_t lane = Lane(stride);

  std::vector<unsigned char>& records = b.records;
  records.assign(size_t{v} * stride, 0);  // the wide stride's padding stays zero
  for (size_t i = 0; i < v; ++i) {
    unsigned char* r = records.data() + i * stride;
    for (int a = 0; a < 3; ++a) {
      const auto offset = static_cast<uint32_t>(int64_t{q[3 * i + a]} - lo[a]);
      if (lane == 2) {
        const auto narrow = static_cast<uint16_t>(offset);
        std::memcpy(r + 2 * a, &narrow, 2);
      } else {
        std::memcpy(r + 4 * a, &offset, 4);
      }
    }
    r[3 * lane] = static_cast<unsigned char>(in[at.copies + i]);
    r[3 * lane + 1] = static_cast<unsigned char>(in[at.border + i]);
  }
  std::vector<uint32_t>& indices = b.indices;
  indices.resize(size_t{t} * 3);
  if (t > 0) std::memcpy(indices.data(), in + at.indices, 12 * size_t{t});
  PositionsOf(in, v, &b.positions);
  PredictNormals(b.positions, indices.data(), t, &b.sum, &b.predicted);
  const std::vector<uint32_t>& predicted = b.predicted;

  std::vector<unsigned char>& streams = b.streams;
  streams.clear();
  size_t vertex_bytes = 0, index_bytes = 0;
  if (v > 0 || t > 0) {
    SetIndexCodecVersion();
    const size_t normal_bytes = 4 * size_t{v};
    streams.resize(meshopt_encodeVertexBufferBound(v, stride) + normal_bytes +
                   meshopt_encodeIndexBufferBound(indices.size(), v));
    vertex_bytes =
        meshopt_encodeVertexBuffer(streams.data(), streams.size(), records.data(), v, stride);
    assert(vertex_bytes > 0);
    for (size_t i = 0; i < v; ++i) {
      const uint32_t r = Residual(LoadU32(in + at.normals + 4 * i), predicted[i]);
      std::memcpy(streams.data() + vertex_bytes + 4 * i, &r, 4);
    }
    unsigned char* index_at = streams.data() + vertex_bytes + normal_bytes;
    index_bytes = meshopt_encodeIndexBuffer(index_at, streams.size() - vertex_bytes - normal_bytes,
                                            indices.data(), indices.size());
    assert(index_bytes > 0 || t == 0);
    streams.resize(vertex_bytes + normal_bytes + index_bytes);
  }

  std::string out(kMeshoptHeader, '\0');
  std::memcpy(out.data(), kMeshoptMagic, 4);
  std::memcpy(out.data() + 4, in + 4, 28);  // version, key, chunk size, V, T
  for (int a = 0; a < 3; ++a) StoreU32(out.data() + 32 + 4 * a, static_cast<uint32_t>(lo[a]));
  StoreU32(out.data() + 44, stride);
  StoreU32(out.data() + 48, static_cast<uint32_t>(vertex_bytes));
  StoreU32(out.data() + 52, static_cast<uint32_t>(index_bytes));
  if (!streams.empty()) {
    out.resize(kMeshoptHeader + ZSTD_compressBound(streams.size()));
    ZSTD_CCtx* c = Zstd().c;
    ZSTD_CCtx_reset(c, ZSTD_reset_session_and_parameters);
    ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, kMeshoptZstdLevel);
    // The frame's 4-byte content checksum turns most corruption into a decode error
    // rather than a hash mismatch; the content size lets the decoder check sizes first.
    ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
    ZSTD_CCtx_setParameter(c, ZSTD_c_contentSizeFlag, 1);
    const size_t z = ZSTD_compress2(c, out.data() + kMeshoptHeader, out.size() - kMeshoptHeader,
                                    streams.data(), streams.size());
    assert(!ZSTD_isError(z));
    out.resize(kMeshoptHeader + z);
  }
  return out;
}

Expected<std::string> DecodeMeshopt(std::string_view payload, uint64_t max_triangles) {
  auto fail = [](const char* why) { return Unexpected(why); };
  if (payload.size() < kMeshoptHeader || std::memcmp(payload.data(), kMeshoptMagic, 4) != 0)
    return fail("bad meshopt chunk magic");
  const char* in = payload.data();
  const uint32_t v = LoadU32(in + 24), t = LoadU32(in + 28);
  if (t > max_triangles || v > 3 * uint64_t{t}) return fail("chunk counts out of range");
  const int64_t base[3] = {static_cast<int32_t>(LoadU32(in + 32)),
                           static_cast<int32_t>(LoadU32(in + 36)),
                           static_cast<int32_t>(LoadU32(in + 40))};
  const uint32_t stride = LoadU32(in + 44);
  if (stride != kNarrowStride && stride != kWideStride) return fail("bad meshopt vertex stride");
  const size_t lane = Lane(stride);
  const size_t vertex_bytes = LoadU32(in + 48), index_bytes = LoadU32(in + 52);
  const size_t normal_bytes = 4 * size_t{v};
  const std::string_view frame = payload.substr(kMeshoptHeader);
  if (v == 0 && t == 0) {
    if (vertex_bytes != 0 || index_bytes != 0 || !frame.empty())
      return fail("an empty meshopt chunk with data");
    std::string out(kCanonicalHeader, '\0');
    std::memcpy(out.data(), kCanonicalMagic, 4);
    std::memcpy(out.data() + 4, in + 4, 28);
    return out;
  }
  // The codecs' worst cases bound what the zstd frame may expand to.
  if (vertex_bytes > meshopt_encodeVertexBufferBound(v, stride) ||
      index_bytes > meshopt_encodeIndexBufferBound(3 * size_t{t}, v))
    return fail("meshopt stream sizes out of range");
  const size_t content = vertex_bytes + normal_bytes + index_bytes;
  // meshopt's streams of real chunks compress about 2:1; a frame claiming far more is a
  // decompression bomb, refused before anything is allocated.
  if (content > kMaxExpansion * frame.size() + 65536)
    return fail("the zstd frame claims an implausible expansion");
  if (ZSTD_findFrameCompressedSize(frame.data(), frame.size()) != frame.size())
    return fail("the zstd frame is truncated or followed by other bytes");
  if (ZSTD_getFrameContentSize(frame.data(), frame.size()) != content)
    return fail("the zstd frame's size does not match the meshopt streams");
  CodecBuffers& b = Buffers();
  std::vector<unsigned char>& streams = b.streams;
  streams.resize(content);
  const size_t got =
      ZSTD_decompressDCtx(Zstd().d, streams.data(), streams.size(), frame.data(), frame.size());
  if (ZSTD_isError(got) || got != streams.size()) return fail("the zstd frame does not decode");

  const CanonicalLayout at(v, t);
  std::string out(at.end, '\0');
  char* o = out.data();
  std::memcpy(o, kCanonicalMagic, 4);
  std::memcpy(o + 4, in + 4, 28);
  std::vector<uint32_t>& indices = b.indices;
  indices.resize(3 * size_t{t});
  if (t > 0) {
    if (meshopt_decodeIndexBuffer(indices.data(), indices.size(), 4,
                                  streams.data() + vertex_bytes + normal_bytes, index_bytes) != 0)
      return fail("the meshopt index stream does not decode");
    for (size_t i = 0; i < indices.size(); i += 3) {
      uint32_t* tri = &indices[i];
      if (tri[0] >= v || tri[1] >= v || tri[2] >= v) return fail("chunk index out of range");
      RotateSmallestFirst(tri);
    }
    std::memcpy(o + at.indices, indices.data(), 12 * size_t{t});
  }
  if (v > 0) {
    std::vector<unsigned char>& records = b.records;
    records.resize(size_t{v} * stride);
    if (meshopt_decodeVertexBuffer(records.data(), v, stride, streams.data(), vertex_bytes) != 0)
      return fail("the meshopt vertex stream does not decode");
    std::vector<double>& positions = b.positions;
    positions.resize(3 * size_t{v});
    for (size_t i = 0; i < v; ++i) {
      const unsigned char* r = records.data() + i * stride;
      for (int a = 0; a < 3; ++a) {
        const int64_t p = base[a] + (lane == 2 ? LoadU16(r + 2 * a) : LoadU32(r + 4 * a));
        if (p > std::numeric_limits<int32_t>::max()) return fail("a position out of range");
        StoreU32(o + at.positions + 12 * i + 4 * a, static_cast<uint32_t>(p));
        positions[3 * i + a] = static_cast<double>(p);
      }
      o[at.copies + i] = static_cast<char>(r[3 * lane]);
      o[at.border + i] = static_cast<char>(r[3 * lane + 1]);
      if (lane == 4 && (r[14] != 0 || r[15] != 0)) return fail("non-zero meshopt padding");
    }
    PredictNormals(positions, indices.data(), t, &b.sum, &b.predicted);
    const std::vector<uint32_t>& predicted = b.predicted;
    for (size_t i = 0; i < v; ++i) {
      uint32_t r;
      std::memcpy(&r, streams.data() + vertex_bytes + 4 * i, 4);
      StoreU32(o + at.normals + 4 * i, Unresidual(r, predicted[i]));
    }
  }
  return out;
}

}  // namespace

const char* MeshEncodingName(MeshEncoding encoding) {
  switch (encoding) {
    case MeshEncoding::kRaw:
      return "raw";
    case MeshEncoding::kMeshopt:
      return "meshopt";
  }
  return "unknown";
}

std::optional<MeshEncoding> MeshEncodingFromName(std::string_view name) {
  for (MeshEncoding e : {MeshEncoding::kRaw, MeshEncoding::kMeshopt}) {
    if (name == MeshEncodingName(e)) return e;
  }
  return std::nullopt;
}

bool IsKnownMeshEncoding(MeshEncoding encoding) {
  return encoding == MeshEncoding::kRaw || encoding == MeshEncoding::kMeshopt;
}

std::string EncodeMesh(std::string_view canonical, MeshEncoding encoding) {
  assert(IsKnownMeshEncoding(encoding));
  if (encoding == MeshEncoding::kMeshopt) return EncodeMeshopt(canonical);
  return std::string(canonical);
}

Expected<std::string> DecodeMesh(std::string_view payload, MeshEncoding encoding,
                                 uint64_t max_triangles) {
  if (encoding == MeshEncoding::kRaw) return std::string(payload);
  if (encoding == MeshEncoding::kMeshopt) return DecodeMeshopt(payload, max_triangles);
  return Unexpected("unknown mesh encoding");
}

}  // namespace cave
