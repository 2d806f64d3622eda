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
  return glm::i64vec3(positions[i]) + glm::i64vec3(key.Origin0(chunk_size)) * kPositionScale;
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

void CanonicalizeOrder(ChunkMesh* m) {
  const size_t n = m->positions.size();
  std::vector<uint32_t> remap(n, UINT32_MAX);
  std::vector<uint32_t> order;  // old index of each new vertex
  order.reserve(n);
  auto number = [&](uint32_t v) {
    if (remap[v] == UINT32_MAX) {
      remap[v] = static_cast<uint32_t>(order.size());
      order.push_back(v);
    }
    return remap[v];
  };
  for (Triangle& t : m->triangles) {
    // Start at the corner numbered lowest so far (any new number is higher than every
    // old one), or at corner 0 if all three are new; new corners are then numbered in
    // winding order from there, so the triangle comes out smallest-first, and a mesh
    // already in canonical order maps to itself.
    int start = 0;
    for (int c = 1; c < 3; ++c) {
      if (remap[t[c]] != UINT32_MAX &&
          (remap[t[start]] == UINT32_MAX || remap[t[c]] < remap[t[start]]))
        start = c;
    }
    const Triangle old = t;
    for (int c = 0; c < 3; ++c) t[c] = number(old[(start + c) % 3]);
  }
  for (uint32_t v = 0; v < n; ++v) number(v);  // unused vertices, in their order
  auto permute = [&](auto* values) {
    const auto old = *values;
    for (size_t i = 0; i < n; ++i) (*values)[i] = old[order[i]];
  };
  permute(&m->positions);
  permute(&m->normals);
  permute(&m->copies);
  permute(&m->border);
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
