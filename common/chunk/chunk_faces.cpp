#include "common/chunk/chunk_faces.h"

#include <algorithm>
#include <bit>
#include <cassert>

#include <glm/common.hpp>

namespace cave {
namespace {

bool Bit(const uint64_t* row, int x) {
  return (row[x >> 6] >> (x & 63)) & 1;
}

// out = row shifted so that bit x of out is bit x + by of row (by = +1 or -1), for a
// padded row of `words` words.
void ShiftRow(const uint64_t* row, int words, int by, uint64_t* out) {
  for (int w = 0; w < words; ++w) {
    if (by > 0) {
      out[w] = row[w] >> 1 | (w + 1 < words ? row[w + 1] << 63 : 0);
    } else {
      out[w] = row[w] << 1 | (w > 0 ? row[w - 1] >> 63 : 0);
    }
  }
}

struct Leaves {
  int size, band, levels;
  const std::vector<std::vector<uint8_t>>* homogeneous;
  const VoxelGrid* coarse;  // padded like the classification; null without a coarse band

  bool Coarse(const glm::ivec3& v) const {
    return coarse != nullptr && coarse->Get(v.x + 1, v.y + 1, v.z + 1);
  }
  // Edge of the leaf holding chunk voxel v: 2 in the coarse band (the coarser
  // neighbour's voxel), else the largest aligned cube around v that is inside the
  // interior [band, size - band)^3, of one material and clear of the coarse band, else 1.
  int LeafSize(const glm::ivec3& v) const {
    if (Coarse(v)) return 2;
    for (int l = levels; l >= 1; --l) {
      const int s = 1 << l, n = size >> l;
      const glm::ivec3 c = v >> l, o = c << l;
      if (o.x < band || o.y < band || o.z < band || o.x + s > size - band ||
          o.y + s > size - band || o.z + s > size - band) {
        continue;
      }
      if ((*homogeneous)[l][c.x + n * (c.y + n * c.z)] != 0) return s;
    }
    return 1;
  }
};

}  // namespace

void ChunkOwnFaces(const VoxelGrid& window, const glm::ivec3& origin, const glm::ivec3& chunk_lo,
                   int size, int band, ChunkFaceScratch* scratch, std::vector<BoundaryFace>* faces,
                   const VoxelGrid* coarse_band) {
  faces->clear();
  const int s = size;
  const glm::ivec3 c0 = chunk_lo - origin;
  VoxelGrid& e = scratch->padded;  // voxel (x, y, z) is chunk voxel (x - 1, y - 1, z - 1)
  e.AssignBox(window, c0 - 1, glm::ivec3(s + 2));
  const VoxelGrid* coarse = nullptr;
  if (coarse_band != nullptr) {
    scratch->coarse.AssignBox(*coarse_band, c0 - 1, glm::ivec3(s + 2));
    coarse = &scratch->coarse;
  }
  const int words = e.words_per_row();
  // Bits 1..s of a padded row: the chunk's own voxels.
  std::vector<uint64_t> chunk_mask(words, 0), shifted(words), both(words), either(words);
  for (int x = 1; x <= s; ++x) chunk_mask[x >> 6] |= uint64_t{1} << (x & 63);
  bool any_air = false;
  for (int z = 1; z <= s && !any_air; ++z)
    for (int y = 1; y <= s && !any_air; ++y) {
      const uint64_t* row = e.Row(y, z);
      for (int w = 0; w < words; ++w) any_air = any_air || (~row[w] & chunk_mask[w]) != 0;
    }
  if (!any_air) return;  // all stone: no air leaf, no face

  // Levels of aligned cubes that can lie inside the interior: edge 2^l <= s - 2 * band.
  int levels = 0;
  while ((2 << levels) <= s - 2 * band) ++levels;
  auto& hom = scratch->homogeneous;
  hom.resize(levels + 1);
  for (int l = 1; l <= levels; ++l) {
    const int n = s >> l;
    hom[l].assign(static_cast<size_t>(n) * n * n, 0);
    const int m = n * 2;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y) {
        if (l == 1) {
          // The four rows of this (y, z) pair, ANDed and ORed word by word: a 2^3 cube
          // is all stone if both its bits are set in the AND, all air if both are clear
          // in the OR.
          const uint64_t *r0 = e.Row(2 * y + 1, 2 * z + 1), *r1 = e.Row(2 * y + 2, 2 * z + 1),
                         *r2 = e.Row(2 * y + 1, 2 * z + 2), *r3 = e.Row(2 * y + 2, 2 * z + 2);
          for (int w = 0; w < words; ++w) {
            both[w] = r0[w] & r1[w] & r2[w] & r3[w];
            either[w] = r0[w] | r1[w] | r2[w] | r3[w];
          }
          for (int x = 0; x < n; ++x) {
            const int bit = 2 * x + 1;
            const bool stone = Bit(both.data(), bit) && Bit(both.data(), bit + 1);
            const bool air = !Bit(either.data(), bit) && !Bit(either.data(), bit + 1);
            const bool in_band = coarse != nullptr && coarse->Get(bit, 2 * y + 1, 2 * z + 1);
            hom[1][x + n * (y + n * z)] = in_band ? 0 : (stone ? 1 : (air ? 2 : 0));
          }
          continue;
        }
        for (int x = 0; x < n; ++x) {
          uint8_t all = 3;  // bit 0: all stone so far, bit 1: all air so far
          for (int k = 0; k < 8; ++k) {
            const int cx = 2 * x + (k & 1), cy = 2 * y + ((k >> 1) & 1), cz = 2 * z + (k >> 2);
            all &= hom[l - 1][cx + m * (cy + m * cz)];
          }
          hom[l][x + n * (y + n * z)] = all;
        }
      }
  }
  const Leaves leaves{s, band, levels, &hom, coarse};

  // Unit faces between an air voxel of the chunk and a stone neighbour, axis by axis.
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = -1; side <= 1; side += 2) {
      for (int z = 1; z <= s; ++z)
        for (int y = 1; y <= s; ++y) {
          const uint64_t* row = e.Row(y, z);
          const uint64_t* other;
          if (axis == 0) {
            ShiftRow(row, words, side, shifted.data());
            other = shifted.data();
          } else if (axis == 1) {
            other = e.Row(y + side, z);
          } else {
            other = e.Row(y, z + side);
          }
          for (int w = 0; w < words; ++w) {
            for (uint64_t f = ~row[w] & chunk_mask[w] & other[w]; f != 0; f &= f - 1) {
              const glm::ivec3 a(w * 64 + std::countr_zero(f) - 1, y - 1, z - 1);
              glm::ivec3 b = a;
              b[axis] += side;
              glm::ivec3 owner = a;
              int edge = 1;
              if (b[axis] >= 0 && b[axis] < s) {
                const int la = leaves.LeafSize(a), lb = leaves.LeafSize(b);
                // The smaller leaf owns the face; the stone one on a tie.
                const glm::ivec3& holder = la < lb ? a : b;
                edge = std::min(la, lb);
                const int shift = std::countr_zero(static_cast<unsigned>(edge));
                owner = (holder >> shift) << shift;
                if (a[u] != owner[u] || a[v] != owner[v]) continue;  // emitted at its corner
              } else if (leaves.Coarse(a) && coarse->Get(b.x + 1, b.y + 1, b.z + 1)) {
                // Two coarse voxels across the chunk's face: the coarser level's face.
                edge = 2;
                owner = (a >> 1) << 1;
                if (a[u] != owner[u] || a[v] != owner[v]) continue;
              }
              BoundaryFace face;
              face.axis = static_cast<uint8_t>(axis);
              face.plane = chunk_lo[axis] + a[axis] + (side > 0 ? 1 : 0);
              face.u0 = chunk_lo[u] + owner[u];
              face.v0 = chunk_lo[v] + owner[v];
              face.size = edge;
              face.normal_positive = side < 0;  // the air voxel is on the + side
              faces->push_back(face);
            }
          }
        }
    }
  }
  std::sort(faces->begin(), faces->end());
}

namespace {

// AddMarginFaces next to coarser chunks: voxel by voxel (the band is rare: only chunks
// of a mixed-level cover next to a coarser one have it).
void AddBandMarginFaces(const VoxelGrid& window, const glm::ivec3& origin,
                        const glm::ivec3& chunk_lo, int size, int margin, const VoxelGrid& band,
                        bool deep, std::vector<BoundaryFace>* faces) {
  const int fine_shell = deep ? 2 * margin : margin;
  const glm::ivec3 clo = chunk_lo - origin, chi = clo + size;
  const glm::ivec3 lo = clo - 2 * margin, hi = chi + 2 * margin;
  assert(lo.x >= 1 && lo.y >= 1 && lo.z >= 1 && hi.x < window.nx() && hi.y < window.ny() &&
         hi.z < window.nz());
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) {
        const glm::ivec3 p(x, y, z);
        if (window.Get(x, y, z)) continue;
        const glm::ivec3 out = glm::max(clo - p, p - (chi - 1));  // > 0 on axes outside
        const int distance = std::max({out.x, out.y, out.z});
        if (distance <= 0) continue;  // the chunk's own voxel
        const bool p_band = band.Get(x, y, z);
        if (distance > fine_shell && !p_band) continue;
        const glm::ivec3 vl = p + origin;  // lattice
        for (int axis = 0; axis < 3; ++axis) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (int side = -1; side <= 1; side += 2) {
            glm::ivec3 q = p;
            q[axis] += side;
            if (!window.Get(q.x, q.y, q.z)) continue;
            BoundaryFace f;
            f.axis = static_cast<uint8_t>(axis);
            f.plane = side > 0 ? vl[axis] + 1 : vl[axis];
            f.u0 = vl[u];
            f.v0 = vl[v];
            f.size = 1;
            f.normal_positive = side < 0;  // the air voxel is on the + side of the plane
            if (p_band && band.Get(q.x, q.y, q.z)) {
              // Both coarse: the coarser voxel's whole face, from its lowest corner.
              if ((vl[u] & 1) != 0 || (vl[v] & 1) != 0) continue;
              f.size = 2;
            }
            faces->push_back(f);
          }
        }
      }
}

}  // namespace

void AddMarginFaces(const VoxelGrid& window, const glm::ivec3& origin, const glm::ivec3& chunk_lo,
                    int size, int margin, std::vector<BoundaryFace>* faces,
                    const VoxelGrid* coarse_band, bool deep) {
  if (coarse_band != nullptr) {
    AddBandMarginFaces(window, origin, chunk_lo, size, margin, *coarse_band, deep, faces);
    return;
  }
  const glm::ivec3 lo = chunk_lo - margin - origin, hi = chunk_lo + size + margin - origin;
  const glm::ivec3 clo = chunk_lo - origin, chi = clo + size;
  assert(lo.x >= 1 && lo.y >= 1 && lo.z >= 1 && hi.x < window.nx() && hi.y < window.ny() &&
         hi.z < window.nz());
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y) {
      const uint64_t* row = window.Row(y, z);
      const bool row_in_chunk = y >= clo.y && y < chi.y && z >= clo.z && z < chi.z;
      for (int w = lo.x >> 6; w <= (hi.x - 1) >> 6; ++w) {
        // Air voxels with a stone neighbour (the others have no face).
        const int words = window.words_per_row();
        uint64_t near = row[w] << 1 | row[w] >> 1 | window.Row(y - 1, z)[w] |
                        window.Row(y + 1, z)[w] | window.Row(y, z - 1)[w] | window.Row(y, z + 1)[w];
        if (w > 0) near |= row[w - 1] >> 63;
        if (w + 1 < words) near |= row[w + 1] << 63;
        uint64_t air = ~row[w] & near;
        const int first = std::max(lo.x - w * 64, 0), last = std::min(hi.x - w * 64, 64);
        air &= ~uint64_t{0} << first;
        if (last < 64) air &= (uint64_t{1} << last) - 1;
        for (; air != 0; air &= air - 1) {
          const int x = w * 64 + std::countr_zero(air);
          if (row_in_chunk && x >= clo.x && x < chi.x) continue;
          const glm::ivec3 p(x, y, z);
          for (int axis = 0; axis < 3; ++axis) {
            for (int side = -1; side <= 1; side += 2) {
              glm::ivec3 q = p;
              q[axis] += side;
              if (!window.Get(q.x, q.y, q.z)) continue;
              const glm::ivec3 vl = p + origin;  // lattice
              BoundaryFace f;
              f.axis = static_cast<uint8_t>(axis);
              f.plane = side > 0 ? vl[axis] + 1 : vl[axis];
              f.u0 = vl[(axis + 1) % 3];
              f.v0 = vl[(axis + 2) % 3];
              f.size = 1;
              f.normal_positive = side < 0;  // the air voxel is on the + side of the plane
              faces->push_back(f);
            }
          }
        }
      }
    }
}

}  // namespace cave
