#include "common/mesh/mesh_writer.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/common/base/failure_reason.h"

namespace cave {
namespace {

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CAVE_TEST_TMPDIR) / "mesh_writer";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A tetrahedron with float-representable values (lattice, halves and a fixed-point
// fraction), optionally with normals.
Mesh Tetrahedron(bool with_normals) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1.5, 0, 0}, {0, -2, 0}, {0.25, 0.75, 1048576.0 + 0.5}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  if (with_normals) {
    m.normals = {{0, 0, -1}, {double(0.6f), double(0.8f), 0}, {0, -1, 0}, {-0.125, 0.5, 0.375}};
  }
  return m;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(MeshWriterTest, PlyRoundTripIsBitExact) {
  for (bool with_normals : {false, true}) {
    const Mesh m = Tetrahedron(with_normals);
    const std::string path = TempPath(with_normals ? "normals.ply" : "plain.ply");
    const Status written = WriteMesh(m, path);
    ASSERT_TRUE(written) << written.error();
    const Expected<Mesh> back = ReadPly(path);
    ASSERT_TRUE(back.has_value()) << back.error();
    EXPECT_EQ(back->positions, m.positions);
    EXPECT_EQ(back->normals, m.normals);
    EXPECT_EQ(back->triangles, m.triangles);
    // Header (9 or 12 lines) + 12 or 24 bytes a vertex + 13 bytes a face.
    const std::string bytes = ReadText(path);
    const std::string header_end = "end_header\n";
    const size_t body = bytes.find(header_end) + header_end.size();
    EXPECT_EQ(bytes.size() - body, 4 * (with_normals ? 24u : 12u) + 4 * 13u);
    EXPECT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\nelement vertex 4\n", 0), 0u);
  }
}

TEST(MeshWriterTest, ReadPlyRejectsCorruptFiles) {
  const std::string path = TempPath("corrupt.ply");
  const Status written = WriteMesh(Tetrahedron(false), path);
  ASSERT_TRUE(written) << written.error();
  std::string error;
  std::string bytes = ReadText(path);
  {
    std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 1);  // truncated
  }
  error = testing::FailureReason(ReadPly(path));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("size"), std::string::npos) << error;
  bytes[bytes.size() - 13] = 4;  // last face claims four indices
  { std::ofstream(path, std::ios::binary) << bytes; }
  error = testing::FailureReason(ReadPly(path));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("not a triangle"), std::string::npos) << error;
  bytes[bytes.size() - 13] = 3;
  bytes[bytes.size() - 4] = 7;  // last index 7 >= 4 vertices
  { std::ofstream(path, std::ios::binary) << bytes; }
  error = testing::FailureReason(ReadPly(path));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  { std::ofstream(path, std::ios::binary) << "ply\nformat ascii 1.0\nend_header\n"; }
  error = testing::FailureReason(ReadPly(path));
  EXPECT_FALSE(error.empty());
  error = testing::FailureReason(ReadPly(TempPath("missing.ply")));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("missing.ply"), std::string::npos) << error;
}

TEST(MeshWriterTest, ObjHasOneLinePerElement) {
  for (bool with_normals : {false, true}) {
    const Mesh m = Tetrahedron(with_normals);
    const std::string path = TempPath(with_normals ? "normals.obj" : "plain.obj");
    const Status written = WriteMesh(m, path);
    ASSERT_TRUE(written) << written.error();
    std::ifstream in(path);
    std::map<std::string, int> counts;
    std::string line, first_face;
    while (std::getline(in, line)) {
      const std::string tag = line.substr(0, line.find(' '));
      ++counts[tag];
      if (tag == "f" && first_face.empty()) first_face = line;
    }
    std::map<std::string, int> expected = {{"v", 4}, {"f", 4}};
    if (with_normals) expected["vn"] = 4;
    EXPECT_EQ(counts, expected);
    EXPECT_EQ(first_face, with_normals ? "f 1//1 3//3 2//2" : "f 1 3 2");
  }
  // Shortest round-trip decimals.
  std::ifstream in(TempPath("plain.obj"));
  std::string line;
  for (int i = 0; i < 4; ++i) std::getline(in, line);
  EXPECT_EQ(line, "v 0.25 0.75 1048576.5");
}

TEST(MeshWriterTest, FailsCleanly) {
  std::string error =
      testing::FailureReason(WriteMesh(Tetrahedron(true), TempPath("no/such/dir/x.ply")));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("no/such/dir/x.ply"), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
  error = testing::FailureReason(WriteMesh(Tetrahedron(true), TempPath("no/such/dir/x.obj")));
  EXPECT_FALSE(error.empty());

  Mesh bad = Tetrahedron(true);
  bad.normals.pop_back();
  error = testing::FailureReason(WriteMesh(bad, TempPath("bad_normals.ply")));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("normals"), std::string::npos) << error;
  bad = Tetrahedron(false);
  bad.triangles[0][1] = 4;
  error = testing::FailureReason(WriteMesh(bad, TempPath("bad_index.ply")));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(TempPath("bad_index.ply")));
}

}  // namespace
}  // namespace cave
