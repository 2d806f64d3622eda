#include "common/surface/corner_fans.h"

#include <array>
#include <cassert>
#include <numeric>

namespace cave {
namespace {

struct Table {
  std::array<std::array<int8_t, kUnitFacesPerCorner>, 256> fan{};
  std::array<int8_t, 256> count{};
};

int Bit(int o, int axis) {
  return (o >> axis) & 1;
}

// The unit face between two offsets that differ in exactly one bit.
int FaceBetween(int o1, int o2) {
  const int diff = o1 ^ o2;
  const int a = diff == 1 ? 0 : (diff == 2 ? 1 : 2);
  assert(diff == 1 || diff == 2 || diff == 4);
  return UnitFaceIndex(a, Bit(o1, (a + 1) % 3), Bit(o1, (a + 2) % 3));
}

int Find(std::array<int, kUnitFacesPerCorner>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

Table BuildTable() {
  Table t;
  for (int config = 0; config < 256; ++config) {
    auto stone = [&](int o) { return (config >> o) & 1; };
    std::array<bool, kUnitFacesPerCorner> surface{};
    for (int a = 0; a < 3; ++a)
      for (int ou = 0; ou < 2; ++ou)
        for (int ov = 0; ov < 2; ++ov) {
          const int lo = (ou << ((a + 1) % 3)) | (ov << ((a + 2) % 3));
          surface[UnitFaceIndex(a, ou, ov)] = stone(lo) != stone(lo | (1 << a));
        }
    std::array<int, kUnitFacesPerCorner> parent;
    std::iota(parent.begin(), parent.end(), 0);
    for (int b = 0; b < 3; ++b) {
      for (int side = 0; side < 2; ++side) {
        const int c = (b + 1) % 3, d = (b + 2) % 3;
        // The four voxels around the half-edge, in cyclic order.
        std::array<int, 4> ring;
        const int cyc[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int i = 0; i < 4; ++i) ring[i] = (side << b) | (cyc[i][0] << c) | (cyc[i][1] << d);
        // Pair the two faces bounding each maximal run of air.
        for (int i = 0; i < 4; ++i) {
          const int prev = ring[(i + 3) % 4], cur = ring[i];
          if (!(stone(prev) && !stone(cur))) continue;  // a run of air starts at i
          int j = i;
          while (!stone(ring[(j + 1) % 4])) j = (j + 1) % 4;
          const int f1 = FaceBetween(prev, cur);
          const int f2 = FaceBetween(ring[j], ring[(j + 1) % 4]);
          parent[Find(parent, f1)] = Find(parent, f2);
        }
      }
    }
    // Rank fans by their smallest face index.
    std::array<int, kUnitFacesPerCorner> rank;
    rank.fill(-1);
    int fans = 0;
    for (int f = 0; f < kUnitFacesPerCorner; ++f) {
      t.fan[config][f] = -1;
      if (!surface[f]) continue;
      const int root = Find(parent, f);
      if (rank[root] < 0) rank[root] = fans++;
      t.fan[config][f] = static_cast<int8_t>(rank[root]);
    }
    t.count[config] = static_cast<int8_t>(fans);
  }
  return t;
}

const Table& GetTable() {
  static const Table table = BuildTable();
  return table;
}

}  // namespace

int CornerFan(uint8_t config, int unit_face) {
  assert(unit_face >= 0 && unit_face < kUnitFacesPerCorner);
  return GetTable().fan[config][unit_face];
}

int CornerFanCount(uint8_t config) {
  return GetTable().count[config];
}

bool IsAlternatingRing(uint8_t ring) {
  return (ring & 0xf) == 0x5 || (ring & 0xf) == 0xa;
}

}  // namespace cave
