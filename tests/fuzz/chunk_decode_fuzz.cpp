// libFuzzer target for the client's chunk decoders (common/chunk/chunk_codec.h and
// chunk_encoding.h): bytes from the network decode cleanly or fail with a reason, never
// crash or read outside the payload (ASan). Beyond that it checks the codec's promise:
// whatever decodes from meshopt is canonical bytes that encode and decode back to
// themselves exactly.
//
// Input layout: byte 0 selects the wire encoding (even: meshopt, odd: raw); the rest is
// Chunk.mesh.
//
// Seeds: tests/fuzz/corpus/chunk_decode_fuzz (meshopt chunks of a small world, an empty
// chunk, a raw chunk). Run: scripts/run-fuzz.sh [SECONDS] (builds the `fuzz` preset).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_encoding.h"

namespace {

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "chunk_decode_fuzz: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const cave::MeshEncoding encoding =
      data[0] % 2 == 0 ? cave::MeshEncoding::kMeshopt : cave::MeshEncoding::kRaw;
  // A copy of exactly the payload, so that ASan sees any read past its end.
  const std::string payload(reinterpret_cast<const char*>(data) + 1, size - 1);
  // A small triangle cap keeps hostile counts from making the fuzzer allocate gigabytes.
  const auto canonical = cave::DecodeMesh(payload, encoding, 1u << 16);
  if (!canonical) {
    Check(!canonical.error().empty(), "a decode failure without a reason");
    return 0;
  }
  uint32_t version = 0;
  const auto mesh = cave::DecodeChunk(*canonical, &version, 1u << 16);
  if (!mesh) {
    Check(!mesh.error().empty(), "a canonical decode failure without a reason");
    return 0;
  }
  if (encoding == cave::MeshEncoding::kMeshopt) {
    Check(cave::EncodeChunk(*mesh, version) == *canonical, "canonical bytes do not re-encode");
    const std::string again = cave::EncodeMesh(*canonical, cave::MeshEncoding::kMeshopt);
    const auto back = cave::DecodeMesh(again, cave::MeshEncoding::kMeshopt, 1u << 16);
    Check(back && *back == *canonical, "meshopt does not round-trip what it decoded");
  }
  return 0;
}
