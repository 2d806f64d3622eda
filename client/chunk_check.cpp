#include "client/chunk_check.h"

#include <cstdio>
#include <optional>
#include <utility>

#include "common/chunk/chunk_encoding.h"

namespace cave {
namespace {

std::string Hex(uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

}  // namespace

std::string CheckChunk(const protocol::ChunkData& chunk, const protocol::WorldInfo& world,
                       std::string* kind, ChunkMesh* decoded) {
  std::string tag, why;
  const std::string name = "chunk " + chunk.key.ToString();
  uint32_t version = 0;
  std::string error;
  if (const uint64_t actual = HashBytes(chunk.mesh); actual != chunk.hash) {
    tag = "hash";
    why = name + ": hash " + Hex(chunk.hash) + " does not match its bytes (" + Hex(actual) + ")";
  } else if (std::optional<ChunkMesh> mesh = DecodeChunk(chunk.mesh, &version, &error); !mesh) {
    tag = "decode";
    why = name + " does not decode: " + error;
  } else if (mesh->key != chunk.key || mesh->chunk_size != static_cast<int>(world.chunk_size) ||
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
  if (kind) *kind = tag;
  return why;
}

}  // namespace cave
