#include "common/chunk/chunk_mesh.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace cave {
namespace {

double SignNotZero(double v) {
  return v >= 0.0 ? 1.0 : -1.0;
}

int16_t ToSnorm16(double v) {
  return static_cast<int16_t>(std::lround(std::clamp(v, -1.0, 1.0) * 32767.0));
}

}  // namespace

glm::i64vec3 ChunkMesh::WorldPosition(size_t i) const {
  return glm::i64vec3(positions[i]) + glm::i64vec3(key.Origin(chunk_size)) * kPositionScale;
}

Mesh ChunkMesh::ToMesh(double voxel_size) const {
  Mesh m;
  m.positions.reserve(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    m.positions.push_back(glm::dvec3(WorldPosition(i)) * (voxel_size / kPositionScale));
  }
  for (uint32_t n : normals) m.normals.push_back(DecodeOctahedral(n));
  m.triangles = triangles;
  return m;
}

uint32_t EncodeOctahedral(const glm::dvec3& n) {
  const double l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  if (!(l1 > 0.0)) return 0;
  double x = n.x / l1, y = n.y / l1;
  if (n.z < 0.0) {
    const double ox = (1.0 - std::abs(y)) * SignNotZero(x);
    const double oy = (1.0 - std::abs(x)) * SignNotZero(y);
    x = ox;
    y = oy;
  }
  return static_cast<uint16_t>(ToSnorm16(x)) |
         (static_cast<uint32_t>(static_cast<uint16_t>(ToSnorm16(y))) << 16);
}

glm::dvec3 DecodeOctahedral(uint32_t packed) {
  const double x = static_cast<int16_t>(packed & 0xffff) / 32767.0;
  const double y = static_cast<int16_t>(packed >> 16) / 32767.0;
  glm::dvec3 n(x, y, 1.0 - std::abs(x) - std::abs(y));
  if (n.z < 0.0) {
    const double ox = (1.0 - std::abs(n.y)) * SignNotZero(n.x);
    const double oy = (1.0 - std::abs(n.x)) * SignNotZero(n.y);
    n.x = ox;
    n.y = oy;
  }
  const double len = glm::length(n);
  return len > 0.0 ? n / len : glm::dvec3(0.0);
}

}  // namespace cave
