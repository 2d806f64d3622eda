// ValidateMesh and CountTJunctions on a closed lattice surface of about a million
// triangles: the surface of an n^3 box cut into unit squares (12 n^2 triangles; n = 289
// gives 1,002,252), integer coordinates like an unsmoothed boundary surface (thesis 3.3).
#include <cstdint>
#include <unordered_map>

#include <benchmark/benchmark.h>

#include "common/mesh/mesh_validation.h"

namespace cave {
namespace {

Mesh LatticeBoxSurface(int n) {
  Mesh mesh;
  std::unordered_map<uint64_t, uint32_t> index;  // only looked up: order cannot leak
  const auto vertex = [&](glm::ivec3 p) {
    const uint64_t key = uint64_t(p.x) << 42 | uint64_t(p.y) << 21 | uint64_t(p.z);
    const auto [it, inserted] = index.try_emplace(key, uint32_t(mesh.positions.size()));
    if (inserted) mesh.positions.emplace_back(p);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) is right-handed
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          glm::ivec3 q[4];
          for (int k = 0; k < 4; ++k) {
            q[k][axis] = side * n;
            q[k][u] = i + (k == 1 || k == 2);
            q[k][v] = j + (k >= 2);
          }
          // u x v = +axis, so q0 q1 q2 q3 is counter-clockwise seen from +axis.
          const uint32_t a = vertex(q[0]), b = vertex(q[1]), c = vertex(q[2]), d = vertex(q[3]);
          if (side == 1) {
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
          } else {
            mesh.triangles.push_back({a, c, b});
            mesh.triangles.push_back({a, d, c});
          }
        }
      }
    }
  }
  return mesh;
}

const Mesh& MillionTriangles() {
  static const Mesh mesh = LatticeBoxSurface(289);
  return mesh;
}

void BM_ValidateMesh(benchmark::State& state) {
  const Mesh& mesh = MillionTriangles();
  for (auto _ : state) {
    MeshReport report = ValidateMesh(mesh);
    if (!report.closed_manifold() || report.genus.size() != 1) state.SkipWithError("not closed");
    benchmark::DoNotOptimize(report);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(mesh.triangles.size()));
}
BENCHMARK(BM_ValidateMesh)->Unit(benchmark::kMillisecond);

void BM_CountTJunctions(benchmark::State& state) {
  const Mesh& mesh = MillionTriangles();
  for (auto _ : state) {
    const auto junctions = CountTJunctions(mesh);
    if (junctions != 0u) state.SkipWithError("unexpected T-junctions");
    benchmark::DoNotOptimize(junctions);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(mesh.triangles.size()));
}
BENCHMARK(BM_CountTJunctions)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cave
