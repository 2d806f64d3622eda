#include "common/mesh/mesh_validation.h"

#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace cave {
namespace {

// Builds meshes from positions, welding equal positions into one vertex, so shapes that
// touch share vertex indices exactly as the pipeline's meshes do.
class MeshBuilder {
 public:
  uint32_t Vertex(const glm::dvec3& p) {
    const auto key = std::make_tuple(p.x, p.y, p.z);
    const auto [it, inserted] =
        index_.try_emplace(key, static_cast<uint32_t>(mesh_.positions.size()));
    if (inserted) mesh_.positions.push_back(p);
    return it->second;
  }
  void AddTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    mesh_.triangles.push_back({Vertex(a), Vertex(b), Vertex(c)});
  }
  // Quad a b c d (counter-clockwise from the front) as triangles abc, acd.
  void AddQuad(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
    AddTriangle(a, b, c);
    AddTriangle(a, c, d);
  }
  // Axis-aligned box [lo, hi], two triangles a face, front faces outward.
  void AddBox(const glm::dvec3& lo, const glm::dvec3& hi) {
    const glm::dvec3 centre = (lo + hi) / 2.0;
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        glm::dvec3 q[4];
        for (int i = 0; i < 4; ++i) {
          q[i][axis] = side ? hi[axis] : lo[axis];
          q[i][u] = (i == 1 || i == 2) ? hi[u] : lo[u];
          q[i][v] = (i >= 2) ? hi[v] : lo[v];
        }
        // Counter-clockwise from outside: flip when the normal points inward.
        if (glm::dot(glm::cross(q[1] - q[0], q[2] - q[0]), q[0] - centre) < 0)
          std::swap(q[1], q[3]);
        AddQuad(q[0], q[1], q[2], q[3]);
      }
    }
  }
  const Mesh& mesh() const { return mesh_; }
  Mesh& mesh() { return mesh_; }

 private:
  Mesh mesh_;
  std::map<std::tuple<double, double, double>, uint32_t> index_;
};

Mesh UnitCube() {
  MeshBuilder b;
  b.AddBox(glm::dvec3(0.0), glm::dvec3(1.0));
  return b.mesh();
}

TEST(MeshValidationTest, UnitCubeIsClosedGenusZero) {
  const Mesh cube = UnitCube();
  ASSERT_EQ(cube.positions.size(), 8u);
  const MeshReport r = ValidateMesh(cube);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_EQ(r.edges, 18u);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_EQ(r.duplicate_triangles, 0u);
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_TRUE(r.components[0].closed);
  EXPECT_TRUE(r.components[0].oriented);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, std::vector<int64_t>{0});
  EXPECT_EQ(r.impossible_euler_components, 0u);
}

TEST(MeshValidationTest, MissingTriangleLeavesThreeOpenEdges) {
  Mesh cube = UnitCube();
  cube.triangles.pop_back();
  const MeshReport r = ValidateMesh(cube);
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.open_edges, 3u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);  // the hole's rim vertices are open fans
  EXPECT_FALSE(r.components[0].closed);
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_TRUE(r.genus.empty());
}

TEST(MeshValidationTest, FlippedTriangleIsInconsistent) {
  Mesh cube = UnitCube();
  std::swap(cube.triangles[5][1], cube.triangles[5][2]);
  const MeshReport r = ValidateMesh(cube);
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_FALSE(r.components[0].oriented);
  EXPECT_TRUE(r.genus.empty());
}

TEST(MeshValidationTest, DuplicateTriangleIsFoundInAnyOrientation) {
  Mesh cube = UnitCube();
  const Triangle t = cube.triangles[3];
  cube.triangles.push_back({t[2], t[1], t[0]});
  const MeshReport r = ValidateMesh(cube);
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.duplicate_triangles, 1u);
  EXPECT_EQ(r.nonmanifold_edges, 3u);
}

TEST(MeshValidationTest, CubesSharingACornerHaveANonmanifoldVertex) {
  MeshBuilder b;
  b.AddBox(glm::dvec3(0.0), glm::dvec3(1.0));
  b.AddBox(glm::dvec3(1.0), glm::dvec3(2.0));
  ASSERT_EQ(b.mesh().positions.size(), 15u);
  const MeshReport r = ValidateMesh(b.mesh());
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.open_edges + r.nonmanifold_edges + r.inconsistent_edges, 0u);
  // One component by shared vertex, chi = 15 - 36 + 24 = 3: no closed orientable surface.
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_EQ(r.euler_characteristic, 3);
  EXPECT_EQ(r.impossible_euler_components, 1u);
  EXPECT_TRUE(r.genus.empty());
}

TEST(MeshValidationTest, CubesSharingAnEdgeHaveANonmanifoldEdge) {
  MeshBuilder b;
  b.AddBox(glm::dvec3(0.0), glm::dvec3(1.0));
  b.AddBox(glm::dvec3(1.0, 1.0, 0.0), glm::dvec3(2.0, 2.0, 1.0));
  const MeshReport r = ValidateMesh(b.mesh());
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);  // fans join through the shared edge
}

TEST(MeshValidationTest, BowTieVertexIsNonmanifoldButABoundaryFanIsNot) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 5, 2}};  // an open strip: one fan per vertex
  MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  EXPECT_EQ(r.open_edges, 4u);
  m.triangles.push_back({0, 3, 4});  // touches the strip at vertex 0 only
  r = ValidateMesh(m);
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.components.size(), 1u);
}

// A torus of n x m quads on a (u, v) grid that wraps both ways.
Mesh Torus(int n, int m) {
  Mesh torus;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
      torus.positions.push_back(
          {(3 + std::cos(v)) * std::cos(u), std::sin(v), (3 + std::cos(v)) * std::sin(u)});
    }
  }
  const auto id = [&](int i, int j) { return static_cast<uint32_t>((i % n) * m + j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      torus.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      torus.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  }
  return torus;
}

TEST(MeshValidationTest, TorusHasGenusOne) {
  const MeshReport r = ValidateMesh(Torus(12, 8));
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_EQ(r.genus, std::vector<int64_t>{1});
}

TEST(MeshValidationTest, SeparateShapesAreSeparateComponents) {
  MeshBuilder b;
  b.AddBox(glm::dvec3(0.0), glm::dvec3(1.0));
  b.AddBox(glm::dvec3(5.0), glm::dvec3(6.0));
  Mesh m = b.mesh();
  const Mesh torus = Torus(6, 5);
  const auto offset = static_cast<uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), torus.positions.begin(), torus.positions.end());
  for (const Triangle& t : torus.triangles) {
    m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  m.positions.push_back({9, 9, 9});  // unused
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.closed_manifold());
  ASSERT_EQ(r.components.size(), 3u);
  EXPECT_EQ(r.components[2].triangles, 60u);
  EXPECT_EQ(r.euler_characteristic, 4);
  EXPECT_EQ(r.genus, (std::vector<int64_t>{0, 0, 1}));
  EXPECT_EQ(r.unreferenced_vertices, 1u);
}

TEST(MeshValidationTest, DegenerateTrianglesAreExact) {
  Mesh m;
  const double big = 16777216.0;  // 2^24: products up to 2^48 are still exact
  m.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {big, big + 1, 0}, {big - 1, big, 0}};
  m.triangles = {{0, 1, 2}};  // collinear
  EXPECT_EQ(ValidateMesh(m).degenerate_triangles, 1u);
  m.triangles = {{0, 1, 1}};  // repeated index
  EXPECT_EQ(ValidateMesh(m).degenerate_triangles, 1u);
  EXPECT_EQ(ValidateMesh(m).edges, 0u);
  m.triangles = {{0, 3, 4}};  // cross product z = 2^48 - (2^48 - 1) = 1: a sliver, not zero
  EXPECT_EQ(ValidateMesh(m).degenerate_triangles, 0u);
}

TEST(MeshValidationTest, OutOfRangeIndexIsReportedAndSkipped) {
  Mesh cube = UnitCube();
  cube.triangles.push_back({0, 1, 99});
  const MeshReport r = ValidateMesh(cube);
  EXPECT_EQ(r.triangles_out_of_range, 1u);
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_DOUBLE_EQ(SignedVolume(cube), 1.0);
}

// A 2 x 2 square: left half one quad, right half two quads, so the right side's middle
// vertex (1, 1) sits on the left quad's edge (1, 0)-(1, 2).
Mesh SquareWithCrack(double scale) {
  MeshBuilder b;
  const auto p = [&](double x, double y) { return glm::dvec3(x * scale, y * scale, 0.0); };
  b.AddQuad(p(0, 0), p(1, 0), p(1, 2), p(0, 2));
  b.AddQuad(p(1, 0), p(2, 0), p(2, 1), p(1, 1));
  b.AddQuad(p(1, 1), p(2, 1), p(2, 2), p(1, 2));
  return b.mesh();
}

TEST(MeshValidationTest, TJunctionOnSplitSide) {
  EXPECT_EQ(CountTJunctions(SquareWithCrack(1.0)), std::optional<size_t>(1));
  EXPECT_EQ(CountTJunctions(SquareWithCrack(0.25)), std::optional<size_t>(1));  // 2^-2 lattice
  EXPECT_EQ(CountTJunctions(SquareWithCrack(1000.0)), std::optional<size_t>(1));
  // The crack also shows as open edges: the rim's 7 plus the long edge and its 2 halves.
  EXPECT_EQ(ValidateMesh(SquareWithCrack(1.0)).open_edges, 10u);
  // Patched: split the left quad's long edge at (1, 1).
  MeshBuilder b;
  const auto p = [](double x, double y) { return glm::dvec3(x, y, 0.0); };
  b.AddTriangle(p(0, 0), p(1, 0), p(1, 1));
  b.AddTriangle(p(0, 0), p(1, 1), p(0, 2));
  b.AddTriangle(p(0, 2), p(1, 1), p(1, 2));
  b.AddQuad(p(1, 0), p(2, 0), p(2, 1), p(1, 1));
  b.AddQuad(p(1, 1), p(2, 1), p(2, 2), p(1, 2));
  EXPECT_EQ(CountTJunctions(b.mesh()), std::optional<size_t>(0));
  EXPECT_EQ(ValidateMesh(b.mesh()).open_edges, 7u);  // only the square's rim
  EXPECT_EQ(CountTJunctions(UnitCube()), std::optional<size_t>(0));
}

TEST(MeshValidationTest, TJunctionOnSkewEdge) {
  Mesh m;
  // Edge (0,0,0)-(4,2,6) has gcd 2: its one interior lattice point is (2,1,3).
  m.positions = {{0, 0, 0}, {4, 2, 6}, {0, 5, 0}, {2, 1, 3}, {9, 0, 0}, {9, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_EQ(CountTJunctions(m), std::optional<size_t>(1));
  m.positions[3] = {2, 1, 2};  // near the edge but off it
  EXPECT_EQ(CountTJunctions(m), std::optional<size_t>(0));
}

TEST(MeshValidationTest, TJunctionsNeedLatticeCoordinates) {
  Mesh m = SquareWithCrack(1.0);
  m.positions[0].x = 0.1;  // 55 fraction bits: no exact lattice within 2^52
  EXPECT_EQ(CountTJunctions(m), std::nullopt);
  m.positions[0].x = std::nan("");
  EXPECT_EQ(CountTJunctions(m), std::nullopt);
}

TEST(MeshValidationTest, VolumeAndArea) {
  Mesh cube = UnitCube();
  EXPECT_DOUBLE_EQ(SignedVolume(cube), 1.0);
  EXPECT_DOUBLE_EQ(SurfaceArea(cube), 6.0);
  for (Triangle& t : cube.triangles) std::swap(t[1], t[2]);
  EXPECT_DOUBLE_EQ(SignedVolume(cube), -1.0);
  EXPECT_DOUBLE_EQ(SurfaceArea(cube), 6.0);
  for (glm::dvec3& p : cube.positions) p = p * 2.0 + 10.0;  // closed: origin-independent
  EXPECT_DOUBLE_EQ(SignedVolume(cube), -8.0);
}

}  // namespace
}  // namespace cave
