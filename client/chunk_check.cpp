#include "client/chunk_check.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <utility>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_encoding.h"

namespace cave {
namespace {

std::string Hex(uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

}  // namespace

Status CheckChunk(const protocol::ChunkData& chunk, const protocol::WorldInfo& world,
                  std::string* kind, ChunkMesh* decoded, ChunkCheckInfo* info) {
  std::string tag, why;
  const std::string name = "chunk " + chunk.key.ToString();
  uint32_t version = 0;
  ChunkCheckInfo figures;
  // Raw is checked in place; any other encoding is decoded to canonical bytes first.
  std::optional<Expected<std::string>> unpacked;
  if (chunk.encoding != MeshEncoding::kRaw) {
    const auto t0 = std::chrono::steady_clock::now();
    unpacked = DecodeMesh(chunk.mesh.str(), chunk.encoding);
    figures.decode_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const std::string& canonical = unpacked && *unpacked ? **unpacked : chunk.mesh.str();
  if (unpacked && !*unpacked) {
    tag = "decode";
    why = name + " does not decode from " + MeshEncodingName(chunk.encoding) + ": " +
          unpacked->error();
  } else if (const uint64_t actual = HashBytes(canonical); actual != chunk.hash) {
    figures.canonical_bytes = canonical.size();
    tag = "hash";
    why = name + ": hash " + Hex(chunk.hash) + " does not match its bytes (" + Hex(actual) + ")";
  } else if (Expected<ChunkMesh> mesh = DecodeChunk(canonical, &version); !mesh) {
    figures.canonical_bytes = canonical.size();
    tag = "decode";
    why = name + " does not decode: " + mesh.error();
  } else {
    figures.canonical_bytes = canonical.size();
    figures.triangles = mesh->triangles.size();
    if (mesh->key != chunk.key || mesh->chunk_size != static_cast<int>(world.chunk_size) ||
        version != world.generator_version || mesh->empty() != chunk.empty) {
      tag = "header";
      why = name + " decodes to chunk " + mesh->key.ToString() + ", size " +
            std::to_string(mesh->chunk_size) + ", generator " + std::to_string(version) +
            (mesh->empty() ? ", empty" : ", not empty") + " (announced: size " +
            std::to_string(world.chunk_size) + ", generator " +
            std::to_string(world.generator_version) + (chunk.empty ? ", empty)" : ", not empty)");
    } else if (decoded != nullptr) {
      *decoded = std::move(*mesh);
    }
  }
  if (kind) *kind = tag;
  if (info) *info = figures;
  if (!why.empty()) return Unexpected(std::move(why));
  return OkStatus();
}

}  // namespace cave
