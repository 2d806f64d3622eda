// The wire encodings of a chunk mesh. `raw` is the canonical encoding itself
// (chunk_encoding.h); `meshopt` is a lossless compression of it that decodes back to
// exactly the canonical bytes, so the content hash (over the canonical bytes) checks
// every encoding after decoding.
//
// meshopt layout (all integers little endian; proto/cave/protocol.proto restates it for
// other languages):
//   offset  size
//     0      4   "CVMZ" magic
//     4      4   u32 generator version          } copied from the canonical header
//     8     12   i32 key x, y, z                }
//    20      4   u32 chunk size                 }
//    24      4   u32 vertex count V             }
//    28      4   u32 triangle count T           }
//    32     12   i32 position base bx, by, bz: the per-axis minimum of the positions
//    44      4   u32 record size W: 8 (u16 position offsets) or 16 (u32 offsets)
//    48      4   u32 A, bytes of the vertex stream
//    52      4   u32 B, bytes of the index stream
//    56      .   one zstd frame (with its content size and checksum) holding A + 4V + B
//                bytes: the vertex stream, the normal residuals, the index stream;
//                absent when V = T = 0; nothing follows it.
// Vertex stream: meshoptimizer's vertex codec (meshopt_encodeVertexBuffer, format 0) of
// V records of W bytes:
//   W = 8:  u16 x - bx, u16 y - by, u16 z - bz, u8 copy id, u8 border mask
//   W = 16: u32 x - bx, u32 y - by, u32 z - bz, u8 copy id, u8 border mask, 2 zero bytes
// (offsetting by the minimum keeps a coordinate's bytes from jumping at zero, which
// would defeat the codec's byte-wise deltas).
// Index stream: meshoptimizer's index codec (meshopt_encodeIndexBuffer, format 1) of the
// 3T indices. It keeps the order and winding of triangles but may rotate a triangle's
// corners: the decoder rotates each triangle back to smallest index first, the
// canonical rotation (chunk_mesh.h CanonicalizeOrder), which makes the round trip exact.
// Normal residuals: V x (u16, u16), per half of the octahedral normal (x low) the zigzag
// form ((d << 1) ^ (d >> 15), d the int16 difference actual - predicted mod 2^16) of
// its difference from a prediction made from the decoded positions p (as doubles) and
// canonical triangles: for each triangle (a, b, c) in order, u = p[b] - p[a],
// w = p[c] - p[a], n = u x w = (uy wz - uz wy, uz wx - ux wz, ux wy - uy wx),
// d = nx nx + ny ny + nz nz (left to right); if d > 0 and finite, n * (1 / d) is added
// to the sums of a, b and c in that order; each vertex's prediction is the octahedral
// encoding of its sum, computed as chunk_codec.cpp's Octahedral says. All in IEEE
// double without fused multiply-add, so every decoder gets the encoder's bits. The
// prediction is the generator's inverse-area normal up to the position quantisation,
// so residuals are small: they halve the bytes of the normals.
//
// Measured on the default world's spawn region (tests/bench/chunk_codec_bench.cpp):
// raw 21.9 bytes per triangle (median over chunks), meshopt 5.2.
//
// Thread safety: pure functions (each thread keeps its own zstd contexts).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/base/expected.h"

namespace cave {

// Values as in protocol.proto's MeshEncoding.
enum class MeshEncoding : uint32_t {
  kRaw = 1,      // the canonical encoding (chunk_encoding.h)
  kMeshopt = 2,  // the layout above
};

// "raw", "meshopt"; "unknown" for anything else.
const char* MeshEncodingName(MeshEncoding encoding);
// The encoding named `name` (as MeshEncodingName spells it), or std::nullopt.
std::optional<MeshEncoding> MeshEncodingFromName(std::string_view name);
// True for the values this build encodes and decodes.
bool IsKnownMeshEncoding(MeshEncoding encoding);

// zstd level of the meshopt encoding, chosen with tests/bench/chunk_codec_bench.cpp on
// the default world's spawn region: levels 15 and 19 saved about 1.5 % of the bytes for
// 2.5 to 3.5 times the encode time.
inline constexpr int kMeshoptZstdLevel = 9;

// `canonical` in `encoding`; raw returns a copy. Precondition (asserted): `canonical`
// is a canonical encoding (EncodeChunk output). Only a mesh in canonical order
// (CanonicalizeOrder, as the generator makes them) decodes back to the same bytes.
std::string EncodeMesh(std::string_view canonical, MeshEncoding encoding);

// The canonical bytes of an untrusted `payload` in `encoding` (raw: a copy), or the reason
// it is malformed: bad magic, truncated or trailing bytes, counts above
// `max_triangles` (vertices above 3 x triangles), a zstd frame that does not decode to
// exactly A + 4V + B bytes or claims to expand more than 256 times, a meshopt stream that does not
// decode, an index out of range. Never reads outside `payload`. The result is checked by its hash,
// not here.
Expected<std::string> DecodeMesh(std::string_view payload, MeshEncoding encoding,
                                 uint64_t max_triangles = 1u << 22);

}  // namespace cave
